// rover-bridge live against a real rover-vehicle, checked by a Node client built on
// Foxglove's @foxglove/ws-protocol and @foxglove/omgidl-serialization
// (tests/interop/ws_client): streaming and decoding, client publish allowed and
// refused, every kind of bad input next to a second client, a stalled client next
// to a healthy one, TLS, the client limit and option errors.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "process.hpp"
#include "tls_certs.hpp"
#include "vehicle_args.hpp"

namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using rover::testing::Process;
namespace fs = std::filesystem;

const fs::path kClientDir = ROVER_WS_CLIENT_DIR;

std::string Temp(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("rover_live_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

class LiveTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kClientDir / "node_modules" / "@foxglove" / "ws-protocol")) {
      GTEST_SKIP() << "node_modules missing in " << kClientDir << ": run scripts/setup-node.sh";
    }
    domain_ = rover::testing::FreshDomainId();
  }

  void StartVehicle() {
    vehicle_ = Process::Start(rover::testing::VehicleArgv(ROVER_VEHICLE_BIN, domain_,
                                                          {"--vehicle-id", "rover1", "--course", "flat"}));
    ASSERT_TRUE(vehicle_);
  }

  // Starts the bridge on a free port (--port 0) and reads the URL it prints.
  void StartBridge(std::vector<std::string> extra) {
    std::vector<std::string> argv = {ROVER_BRIDGE_BIN,        "live",   "--domain",
                                     std::to_string(domain_), "--port", "0",
                                     "--progress-interval",   "1"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    StartBridgeProcess(argv);
  }

  // Starts a bridge command that serves on port 0 and reads the URL it prints.
  void StartBridgeProcess(const std::vector<std::string>& argv) {
    bridge_ = Process::Start(argv);
    ASSERT_TRUE(bridge_);
    const auto url = rover::testing::WaitForLogMatch(*bridge_, R"((wss?://127\.0\.0\.1:[0-9]+))", 15s);
    ASSERT_TRUE(url) << bridge_->LogTail();
    url_ = *url;
  }

  std::unique_ptr<Process> StartClient(const std::string& mode, const std::string& out,
                                       std::vector<std::string> extra, const std::string& url = "") {
    std::vector<std::string> argv = {"/usr/bin/env",
                                     "node",
                                     (kClientDir / "ws_client.mjs").string(),
                                     "--url",
                                     url.empty() ? url_ : url,
                                     "--mode",
                                     mode,
                                     "--out",
                                     out};
    argv.insert(argv.end(), extra.begin(), extra.end());
    rover::testing::ProcessOptions options;
    options.extra_env = {"NODE_TLS_REJECT_UNAUTHORIZED=0"};  // the TLS test's self-signed certificate
    return Process::Start(argv, options);
  }

  json RunClient(const std::string& mode, std::vector<std::string> extra, std::chrono::seconds timeout,
                 const std::string& url = "") {
    const std::string out = Temp(mode + "_" + std::to_string(++runs_) + ".json");
    auto client = StartClient(mode, out, std::move(extra), url);
    EXPECT_TRUE(client);
    if (!client) return json{};
    return Finish(*client, out, timeout);
  }

  json Finish(Process& client, const std::string& out, std::chrono::seconds timeout) {
    const auto code = client.Wait(timeout);
    const std::string text = rover::testing::ReadFile(out);
    EXPECT_TRUE(code.has_value()) << "client timed out: " << client.LogTail();
    json j = json::parse(text, nullptr, false);
    EXPECT_FALSE(j.is_discarded()) << "client output: " << text << "\n" << client.LogTail();
    if (j.is_discarded()) return json{};
    EXPECT_EQ(code.value_or(-1), 0) << j.dump(1) << "\n"
                                    << client.LogTail() << "\nbridge:\n"
                                    << bridge_->LogTail();
    return j;
  }

  // Waits until the vehicle's state is advertised (the vehicle is up and discovered).
  void WaitForState() {
    const json j = RunClient("watch",
                             {"--topics", "rt/rover/state", "--seconds", "0.5", "--wait-topics",
                              "rt/rover/state,rt/rover/scene/update,rt/rover/scene/transforms"},
                             30s);
    ASSERT_TRUE(j.contains("topics")) << j.dump(1);
  }

  static bool HasStatusContaining(const json& statuses, const std::string& text) {
    for (const auto& s : statuses) {
      const std::string m = s.is_string() ? s.get<std::string>() : s.value("message", "");
      if (m.find(text) != std::string::npos) return true;
    }
    return false;
  }

  static long VmRssKib(pid_t pid) {
    std::ifstream in("/proc/" + std::to_string(pid) + "/status");
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind("VmRSS:", 0) == 0) return std::strtol(line.c_str() + 6, nullptr, 10);
    }
    return -1;
  }

  int domain_ = 0;
  int runs_ = 0;
  std::string url_;
  std::unique_ptr<Process> vehicle_;
  std::unique_ptr<Process> bridge_;
};

TEST_F(LiveTest, StreamsStateAtFullRateAndTheScene) {
  StartVehicle();
  StartBridge({});
  WaitForState();
  const json j = RunClient(
      "watch",
      {"--topics", "rt/rover/state,rt/rover/scene/update,rt/rover/scene/transforms", "--seconds", "5"}, 30s);
  ASSERT_TRUE(j.contains("stats")) << j.dump(1);
  EXPECT_EQ(j["serverInfo"]["name"], "rover-bridge");
  EXPECT_EQ(j["serverInfo"]["capabilities"].size(), 0u) << "clientPublish must be off by default";
  const auto& topics = j["topics"];
  for (const char* t : {"rt/rover/state", "rt/rover/description", "rt/rover/diagnostics",
                        "rt/rover/scene/update", "rt/rover/scene/transforms", "rt/rover/bridge/live"}) {
    EXPECT_NE(std::find(topics.begin(), topics.end(), t), topics.end())
        << t << " not advertised: " << topics.dump();
  }
  const auto& state = j["stats"]["rt/rover/state"];
  EXPECT_EQ(state["decodeErrors"], 0) << state.dump();
  EXPECT_GE(state["rateHz"].get<double>(), 45.0) << state.dump();
  std::printf("state %.1f Hz, scene update %.1f Hz, transforms %.1f Hz over 5 s\n",
              state["rateHz"].get<double>(), j["stats"]["rt/rover/scene/update"]["rateHz"].get<double>(),
              j["stats"]["rt/rover/scene/transforms"]["rateHz"].get<double>());
  const auto& update = j["stats"]["rt/rover/scene/update"];
  EXPECT_GT(update["count"].get<int>(), 10) << update.dump();
  EXPECT_EQ(update["decodeErrors"], 0) << update.dump();
  bool force_ellipsoid = false;
  for (const auto& e : update["sample"]["entities"]) {
    if (e["id"] == "traction_force") force_ellipsoid = e["spheres"] == 1;
  }
  EXPECT_TRUE(force_ellipsoid) << update.dump();
  const auto& tf = j["stats"]["rt/rover/scene/transforms"];
  EXPECT_GE(tf["rateHz"].get<double>(), 45.0) << tf.dump();
  EXPECT_EQ(tf["decodeErrors"], 0) << tf.dump();
  const auto& frames = tf["sample"]["frames"];
  EXPECT_NE(std::find(frames.begin(), frames.end(), "world->body"), frames.end()) << frames.dump();
  EXPECT_NE(std::find(frames.begin(), frames.end(), "pod_front->contact_front"), frames.end())
      << frames.dump();
}

TEST_F(LiveTest, EveryVehicleOfTheDomainIsServedOnItsKeyedTopics) {
  StartVehicle();
  auto rover2 = Process::Start(rover::testing::VehicleArgv(ROVER_VEHICLE_BIN, domain_,
                                                           {"--vehicle-id", "rover2", "--course", "step40"}));
  ASSERT_TRUE(rover2);
  StartBridge({});
  WaitForState();
  const json j =
      RunClient("watch", {"--topics", "rt/rover/state,rt/rover/description", "--seconds", "3"}, 30s);
  ASSERT_TRUE(j.contains("stats")) << j.dump(1);
  for (const char* id : {"rover1", "rover2"}) {
    const auto& state = j["stats"]["rt/rover/state"]["vehicles"];
    EXPECT_GT(state.value(id, 0), 100) << id << ": " << state.dump();  // 3 s at 50 Hz each
  }
}

TEST_F(LiveTest, AllowedPublishDrivesTheVehicleOtherTopicsAreRefused) {
  StartVehicle();
  StartBridge({"--allow-publish", "rt/cmd_vel"});
  WaitForState();
  // Not allowed: rt/rover/cmd (only rt/cmd_vel was given).
  const json refused = RunClient("publish", {"--publish-topic", "rt/rover/cmd", "--seconds", "1"}, 30s);
  EXPECT_TRUE(HasStatusContaining(refused["newStatuses"], "not allowed")) << refused.dump(1);
  ASSERT_TRUE(refused["after"].is_object()) << refused.dump(1);
  EXPECT_NE(refused["after"]["command_source"], "cmd_vel");
  EXPECT_LT(
      std::abs(refused["after"]["position_x"].get<double>() - refused["before"]["position_x"].get<double>()),
      0.02);

  const json j =
      RunClient("publish", {"--publish-topic", "rt/cmd_vel", "--vx", "0.3", "--seconds", "3"}, 30s);
  ASSERT_TRUE(j["after"].is_object()) << j.dump(1);
  EXPECT_NE(std::find(j["serverInfo"]["capabilities"].begin(), j["serverInfo"]["capabilities"].end(),
                      "clientPublish"),
            j["serverInfo"]["capabilities"].end());
  for (const auto& s : j["newStatuses"]) EXPECT_NE(s["level"], 2) << s.dump();
  EXPECT_EQ(j["after"]["command_source"], "cmd_vel") << j.dump(1);
  EXPECT_GT(j["after"]["measured_vx"].get<double>(), 0.15) << j.dump(1);
  EXPECT_GT(j["after"]["position_x"].get<double>() - j["before"]["position_x"].get<double>(), 0.4)
      << j.dump(1);

  // cdr encoding, written by Foxglove's own OMG IDL writer, is accepted too.
  const json cdr = RunClient("publish", {"--encoding", "cdr", "--vx", "0.2", "--seconds", "1"}, 30s);
  for (const auto& s : cdr["newStatuses"]) EXPECT_NE(s["level"], 2) << s.dump();
  EXPECT_EQ(cdr["after"]["command_source"], "cmd_vel") << cdr.dump(1);
}

TEST_F(LiveTest, PublishIsRefusedByDefault) {
  StartVehicle();
  StartBridge({});
  WaitForState();
  const json j =
      RunClient("publish", {"--publish-topic", "rt/cmd_vel", "--vx", "0.3", "--seconds", "2"}, 30s);
  ASSERT_TRUE(j["after"].is_object()) << j.dump(1);
  EXPECT_TRUE(HasStatusContaining(j["newStatuses"], "client publish is disabled")) << j.dump(1);
  // The refused advertisement is a warning, not an error (a viewer's panels advertise
  // topics they never publish on); the messages sent anyway are errors.
  int advertise_warnings = 0;
  for (const auto& status : j["newStatuses"]) {
    if (status.value("message", "").rfind("advertise rt/cmd_vel: client publish is disabled", 0) == 0) {
      EXPECT_EQ(status["level"], 1) << status.dump();
      ++advertise_warnings;
    }
  }
  EXPECT_EQ(advertise_warnings, 1) << j.dump(1);
  EXPECT_NE(j["after"]["command_source"], "cmd_vel");
  EXPECT_LT(std::abs(j["after"]["position_x"].get<double>() - j["before"]["position_x"].get<double>()), 0.02);
}

TEST_F(LiveTest, EveryBadInputGetsAStatusAndOthersAreServed) {
  StartVehicle();
  StartBridge({"--allow-publish", "rt/cmd_vel"});
  WaitForState();
  const std::string watch_out = Temp("timeline.json");
  auto watcher = StartClient("timeline", watch_out, {"--seconds", "8"});
  ASSERT_TRUE(watcher);
  std::this_thread::sleep_for(1500ms);
  const json bad = RunClient("bad", {}, 40s);
  const json seen = Finish(*watcher, watch_out, 40s);
  ASSERT_TRUE(bad["cases"].is_array()) << bad.dump(1);
  EXPECT_EQ(bad["cases"].size(), 19u);
  for (const auto& c : bad["cases"]) {
    if (c["name"] == "advertise the allowed topic") continue;  // accepted silently: the next cases use it
    EXPECT_GE(c["statuses"].size(), 1u) << "no status for " << c["name"];
  }
  EXPECT_FALSE(bad["closed"].get<bool>()) << "the server dropped the misbehaving client";
  EXPECT_GT(bad["stats"]["rt/rover/state"]["count"].get<int>(), 20) << "bad client no longer served";
  // The other client: never interrupted (every full second >= 40 states, >= 45 Hz overall).
  ASSERT_TRUE(seen["buckets"].is_array()) << seen.dump(1);
  for (const auto& n : seen["buckets"]) EXPECT_GE(n.get<int>(), 40) << seen["buckets"].dump();
  EXPECT_GE(seen["stats"]["rt/rover/state"]["rateHz"].get<double>(), 45.0);
  // Nothing was published: the vehicle never took a cmd_vel.
  EXPECT_NE(seen["stats"]["rt/rover/state"]["last"]["command_source"], "cmd_vel") << seen.dump(1);
  EXPECT_TRUE(bridge_->Running());
}

TEST_F(LiveTest, StalledClientIsDroppedForAloneMemoryStaysBounded) {
  StartVehicle();
  StartBridge({"--send-buffer", "64", "--scene-rate", "50"});
  WaitForState();
  const std::string stall_out = Temp("stalled.json");
  const std::string watch_out = Temp("healthy.json");
  auto stalled = StartClient("watch", stall_out,
                             {"--topics",
                              "rt/rover/state,rt/rover/scene/update,rt/rover/scene/transforms,"
                              "rt/rover/description,rt/rover/diagnostics",
                              "--seconds", "13", "--stall-after", "1", "--stall-for", "10"});
  ASSERT_TRUE(stalled);
  std::this_thread::sleep_for(1500ms);  // the stall begins
  const long rss_start = VmRssKib(bridge_->pid());
  auto healthy = StartClient("timeline", watch_out, {"--seconds", "9"});
  ASSERT_TRUE(healthy);
  long rss_max = rss_start;
  for (int i = 0; i < 18; ++i) {
    std::this_thread::sleep_for(500ms);
    rss_max = std::max(rss_max, VmRssKib(bridge_->pid()));
  }
  const json seen = Finish(*healthy, watch_out, 30s);
  const json s = Finish(*stalled, stall_out, 30s);
  ASSERT_TRUE(seen["buckets"].is_array()) << seen.dump(1);
  for (const auto& n : seen["buckets"]) EXPECT_GE(n.get<int>(), 40) << seen["buckets"].dump();
  EXPECT_GE(seen["stats"]["rt/rover/state"]["rateHz"].get<double>(), 45.0);
  // The stalled client's drops are counted (progress lines: "client N ...: X sent, Y dropped").
  const std::string log = rover::testing::ReadFile(bridge_->log_path());
  const std::regex dropped_re(R"(client [0-9]+ \S+: [0-9]+ sent, ([0-9]+) dropped)");
  long max_dropped = 0;
  for (auto it = std::sregex_iterator(log.begin(), log.end(), dropped_re); it != std::sregex_iterator();
       ++it) {
    max_dropped = std::max(max_dropped, std::stol((*it)[1]));
  }
  EXPECT_GT(max_dropped, 50) << bridge_->LogTail();
  int min_bucket = 1 << 30;
  for (const auto& n : seen["buckets"]) min_bucket = std::min(min_bucket, n.get<int>());
  std::printf(
      "stalled client: %ld dropped; healthy client %.1f Hz, slowest second %d; bridge VmRSS %ld -> max %ld "
      "KiB\n",
      max_dropped, seen["stats"]["rt/rover/state"]["rateHz"].get<double>(), min_bucket, rss_start, rss_max);
  // Bounded: the send buffer is 64 KiB; allow generous slack for allocator noise. Under
  // AddressSanitizer the bridge's freed blocks stay in ASan's quarantine (256 MB by
  // default) instead of being reused, so its RSS grows with what it freed
  // (docs/BENCHMARKS.md "Live Foxglove server"). Twice the slack there; still far below
  // a stalled client's unbounded queue.
#ifdef __SANITIZE_ADDRESS__
  constexpr long kRssSlackKib = 64 * 1024;
#else
  constexpr long kRssSlackKib = 32 * 1024;
#endif
  EXPECT_LT(rss_max - rss_start, kRssSlackKib)
      << "bridge RSS grew from " << rss_start << " to " << rss_max << " KiB";
  // After the stall the stalled client is served again.
  EXPECT_GT(s["stats"]["rt/rover/state"]["count"].get<int>(), s["stalledCount"].get<int>()) << s.dump(1);
}

TEST_F(LiveTest, ServesOverTlsWithASelfSignedCertificate) {
  const std::string dir = fs::path(Temp("x")).parent_path().string();
  ASSERT_TRUE(rover::testing::MakeTlsCa(dir, "self_signed")) << "openssl failed";
  const std::string cert = Temp("self_signed.pem");
  const std::string key = Temp("self_signed.key");
  StartVehicle();
  StartBridge({"--tls-cert", cert, "--tls-key", key});
  ASSERT_EQ(url_.rfind("wss://", 0), 0u) << url_;
  const json j = RunClient(
      "watch", {"--topics", "rt/rover/state", "--seconds", "2", "--wait-topics", "rt/rover/state"}, 30s);
  EXPECT_GT(j["stats"]["rt/rover/state"]["count"].get<int>(), 40) << j.dump(1);
  // Plain ws:// to a TLS server does not connect.
  const std::string plain = "ws://" + url_.substr(6);
  const std::string out = Temp("plain.json");
  auto client = StartClient("watch", out, {"--seconds", "1"}, plain);
  ASSERT_TRUE(client);
  const auto code = client->Wait(20s);
  EXPECT_NE(code.value_or(0), 0);
}

// Mutual TLS: with --tls-client-ca the TLS handshake itself asks for a client
// certificate; none, or one from another CA, gets no connection (logged once per host
// and reason), the right one gets the state.
TEST_F(LiveTest, MutualTlsServesOnlyClientsWithACertificateFromItsCa) {
  const std::string dir = fs::path(Temp("x")).parent_path().string();
  ASSERT_TRUE(rover::testing::MakeTlsCa(dir, "client_ca") && rover::testing::MakeTlsCa(dir, "other_ca"));
  ASSERT_TRUE(rover::testing::MakeTlsLeaf(dir, "server", "client_ca") &&
              rover::testing::MakeTlsLeaf(dir, "laptop", "client_ca") &&
              rover::testing::MakeTlsLeaf(dir, "stranger", "other_ca"))
      << "openssl failed";
  StartVehicle();
  StartBridge({"--tls-cert", Temp("server.pem"), "--tls-key", Temp("server.key"), "--tls-client-ca",
               Temp("client_ca.pem")});
  ASSERT_EQ(url_.rfind("wss://", 0), 0u) << url_;
  const auto refused = [&](const std::vector<std::string>& identity) {
    const std::string out = Temp("mtls_" + std::to_string(++runs_) + ".json");
    std::vector<std::string> extra = {"--seconds", "1"};
    extra.insert(extra.end(), identity.begin(), identity.end());
    auto client = StartClient("watch", out, extra);
    return client && client->Wait(30s).value_or(0) == 1;
  };
  EXPECT_TRUE(refused({})) << "a client without a certificate connected";
  EXPECT_TRUE(refused({"--cert", Temp("stranger.pem"), "--key", Temp("stranger.key")}))
      << "a certificate from another CA connected";
  const json j = RunClient("watch",
                           {"--topics", "rt/rover/state", "--seconds", "2", "--wait-topics", "rt/rover/state",
                            "--cert", Temp("laptop.pem"), "--key", Temp("laptop.key")},
                           30s);
  EXPECT_GT(j["stats"]["rt/rover/state"]["count"].get<int>(), 40) << j.dump(1);
  const std::string log = rover::testing::ReadFile(bridge_->log_path());
  EXPECT_NE(log.find("refused a TLS connection from 127.0.0.1"), std::string::npos) << log;
  // A client CA without TLS is a usage error.
  auto no_tls = Process::Start({ROVER_BRIDGE_BIN, "live", "--domain", std::to_string(domain_), "--port", "0",
                                "--tls-client-ca", Temp("client_ca.pem")});
  ASSERT_TRUE(no_tls);
  EXPECT_EQ(no_tls->Wait(20s).value_or(-1), 2) << no_tls->LogTail();
  EXPECT_NE(rover::testing::ReadFile(no_tls->log_path()).find("--tls-client-ca needs TLS"),
            std::string::npos);
}

TEST_F(LiveTest, MaxClientsAndOptionErrors) {
  StartBridge({"--max-clients", "1"});
  const std::string first_out = Temp("first.json");
  auto first = StartClient("watch", first_out, {"--topics", "rt/rover/bridge/live", "--seconds", "3"});
  ASSERT_TRUE(first);
  std::this_thread::sleep_for(1500ms);
  const std::string second_out = Temp("second.json");
  auto second = StartClient("watch", second_out, {"--seconds", "1"});
  ASSERT_TRUE(second);
  EXPECT_NE(second->Wait(20s).value_or(0), 0) << "a second client was accepted with --max-clients 1";
  EXPECT_NE(rover::testing::ReadFile(second_out).find("503"), std::string::npos)
      << rover::testing::ReadFile(second_out);
  const json j = Finish(*first, first_out, 20s);
  EXPECT_GT(j["stats"]["rt/rover/bridge/live"]["count"].get<int>(), 0) << j.dump(1);  // status topic decodes

  for (const auto& args : std::vector<std::vector<std::string>>{{"--allow-publish", "rt/rover/state"},
                                                                {"--tls-cert", ROVER_BRIDGE_BIN},
                                                                {"--address", "not-an-address"}}) {
    std::vector<std::string> argv = {ROVER_BRIDGE_BIN,        "live",   "--domain",
                                     std::to_string(domain_), "--port", "0"};
    argv.insert(argv.end(), args.begin(), args.end());
    auto p = Process::Start(argv);
    ASSERT_TRUE(p);
    const auto code = p->Wait(20s);
    ASSERT_TRUE(code.has_value()) << args[0];
    EXPECT_NE(*code, 0) << args[0] << ": " << p->LogTail();
  }
}

}  // namespace

namespace {

TEST_F(LiveTest, VanishedTopicsAreUnadvertised) {
  StartVehicle();
  StartBridge({});
  WaitForState();
  const std::string out = Temp("vanish.json");
  auto watcher = StartClient("watch", out, {"--topics", "rt/rover/state", "--seconds", "6"});
  ASSERT_TRUE(watcher);
  std::this_thread::sleep_for(2s);
  (void)vehicle_->Stop();  // SIGTERM: a clean exit, its writers leave at once
  const json j = Finish(*watcher, out, 30s);
  const auto& gone = j["unadvertised"];
  EXPECT_NE(std::find(gone.begin(), gone.end(), "rt/rover/state"), gone.end()) << j.dump(1);
  EXPECT_GT(j["stats"]["rt/rover/state"]["count"].get<int>(), 50);
}

TEST_F(LiveTest, RecordLiveServesAndRecordsTheScene) {
  StartVehicle();
  const std::string mcap = Temp("live.mcap");
  std::vector<std::string> argv = {ROVER_BRIDGE_BIN,
                                   "record",
                                   "--domain",
                                   std::to_string(domain_),
                                   "-o",
                                   mcap,
                                   "--live",
                                   "--scene",
                                   "--port",
                                   "0",
                                   "--duration",
                                   "8"};
  StartBridgeProcess(argv);
  const json j = RunClient("watch",
                           {"--topics", "rt/rover/state,rt/rover/scene/update", "--seconds", "2",
                            "--wait-topics", "rt/rover/state,rt/rover/scene/update"},
                           30s);
  EXPECT_GT(j["stats"]["rt/rover/state"]["count"].get<int>(), 60) << j.dump(1);
  EXPECT_GT(j["stats"]["rt/rover/scene/update"]["count"].get<int>(), 5) << j.dump(1);
  const auto code = bridge_->Wait(30s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << bridge_->LogTail();
  auto info = Process::Start({ROVER_BRIDGE_BIN, "info", mcap, "--json"});
  ASSERT_TRUE(info);
  EXPECT_EQ(info->Wait(30s).value_or(-1), 0) << info->LogTail();
  const std::string text = rover::testing::ReadFile(info->log_path());
  for (const char* topic :
       {"\"rt/rover/state\"", "\"rt/rover/scene/update\"", "\"rt/rover/scene/transforms\""}) {
    EXPECT_NE(text.find(topic), std::string::npos) << topic << " not recorded:\n" << text.substr(0, 2000);
  }
}

}  // namespace
