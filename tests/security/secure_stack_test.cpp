// DDS Security with the real executables: a keystore made by rover-keystore inside
// the test, the vehicle, operator, recorder and probes each on their own enclave.
//  - the secured stack drives a mission and the recorder enclave records it;
//  - rogue peers (an unsecured Fast DDS participant, the Cyclone DDS peer) publish
//    rt/cmd_vel and rt/rover/cmd: no wheel moves, they read no state;
//  - an enclave without permission to publish rt/rover/cmd, an identity from another
//    CA and a certificate that expired while its process ran get nowhere; the
//    executable whose own files are bad (expired, tampered) exits 2 naming the file;
//  - a revoked enclave (even a stolen copy with the old CRL) drives nothing, and the
//    vehicle whose own credentials expire while it drives stops, wheels first;
//  - the player and live roles take only the topics their grants allow;
//  - on the wire (UDP on loopback, no shared memory): a marker in operator_id is in
//    the datagrams of an unsecured run and in none of a secured run.
#include <arpa/inet.h>
#include <linux/if_ether.h>
#include <linux/if_packet.h>
#include <net/if.h>
#include <netinet/ip.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <atomic>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

#include "geometry_msgsPubSubTypes.h"
#include "process.hpp"
#include "tls_certs.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover/mcap/reader.hpp"
#include "rover_msgsPubSubTypes.h"
#include "vehicle_args.hpp"

namespace rover::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

/// Runs a short-lived command (the keystore tool) and returns its exit code.
int RunTool(const std::vector<std::string>& argv, std::string* log = nullptr) {
  auto p = Process::Start(argv);
  if (!p) return -1;
  const int code = p->Wait(30s).value_or(-1);
  if (log != nullptr) *log = ReadFile(p->log_path());
  return code;
}

/// A time as rover-keystore's --not-before / --not-after take it (UTC, whole seconds).
std::string Utc(std::chrono::system_clock::time_point t) {
  const std::time_t tt = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&tt, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

/// Keeps every rt/rover/state sample of rover1 that one participant receives.
class StateWatch {
 public:
  explicit StateWatch(dds::Participant& participant) {
    auto reader = dds::Reader<msg::VehicleStatePubSubType>::Create(
        participant, topics::kState, [this](const msg::VehicleState& s, const dds::SampleMeta&) {
          if (s.vehicle_id() != "rover1") return;
          double m = 0.0;
          for (double w : s.wheel_rate_command_radps()) m = std::max(m, std::abs(w));
          count_.fetch_add(1);
          max_wheel_.store(std::max(max_wheel_.load(), m));
          last_wheel_.store(m);
          last_mode_.store(static_cast<int>(s.mode()));
        });
    if (reader.ok()) reader_ = std::move(reader).value();
  }
  [[nodiscard]] long count() const { return count_.load(); }
  [[nodiscard]] double max_wheel() const { return max_wheel_.load(); }
  [[nodiscard]] double last_wheel() const { return last_wheel_.load(); }
  [[nodiscard]] int last_mode() const { return last_mode_.load(); }
  void ResetMax() { max_wheel_.store(0.0); }

 private:
  std::atomic<long> count_{0};
  std::atomic<double> max_wheel_{0.0};
  std::atomic<double> last_wheel_{0.0};
  std::atomic<int> last_mode_{-1};
  std::unique_ptr<dds::Reader<msg::VehicleStatePubSubType>> reader_;
};

class SecureStack : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = FreshDomainId();
    dir_ = fs::temp_directory_path() / ("roverlink_secure_" + std::to_string(::getpid()) + "_" + D());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    keystore_ = (dir_ / "keystore").string();
    ASSERT_EQ(RunTool({ROVER_KEYSTORE_BIN, "init", keystore_}), 0);
    for (const char* e : {"vehicle", "operator", "recorder", "monitor"}) {
      ASSERT_EQ(RunTool({ROVER_KEYSTORE_BIN, "create-enclave", keystore_, e}), 0) << e;
    }
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string D() const { return std::to_string(domain_); }
  std::vector<std::string> Sec(const std::string& enclave, const std::string& keystore = "") const {
    return {"--security-keystore", keystore.empty() ? keystore_ : keystore, "--security-enclave", enclave};
  }
  static std::vector<std::string> Cat(std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  }
  std::unique_ptr<Process> Vehicle(const std::vector<std::string>& extra = {}) {
    return Process::Start(
        VehicleArgv(ROVER_VEHICLE_BIN, domain_,
                    Cat({"--vehicle-id", "rover1", "--course", "flat", "--estimator", "truth"}, extra)));
  }
  /// A participant in this process: secured with `enclave`, or unsecured (a rogue).
  std::unique_ptr<dds::Participant> Participant(const std::string& enclave,
                                                const std::string& keystore = "") {
    dds::ParticipantOptions o;
    o.domain_id = domain_;
    o.name = "secure_stack_test";
    if (!enclave.empty()) o.security = {keystore.empty() ? keystore_ : keystore, enclave};
    auto p = dds::Participant::Create(o);
    EXPECT_TRUE(p.ok()) << p.status().message();
    return p.ok() ? std::move(p).value() : nullptr;
  }
  std::string WriteMission(const std::string& text) {
    const auto path = dir_ / "test.mission";
    std::ofstream(path) << text;
    return path.string();
  }

  int domain_ = 0;
  fs::path dir_;
  std::string keystore_;
};

TEST_F(SecureStack, SecuredStackDrivesAMissionAndTheRecorderEnclaveRecordsIt) {
  const std::string recording = (dir_ / "secure.mcap").string();
  auto bridge =
      Process::Start(Cat({ROVER_BRIDGE_BIN, "record", "--domain", D(), "-o", recording}, Sec("recorder")));
  auto vehicle = Vehicle(Sec("vehicle"));
  ASSERT_TRUE(bridge && vehicle);
  auto monitor_participant = Participant("monitor");
  ASSERT_TRUE(monitor_participant);
  StateWatch watch(*monitor_participant);
  ASSERT_TRUE(WaitUntil([&] { return watch.count() > 0; }, 20s)) << vehicle->LogTail();
  auto op = Process::Start(
      Cat({ROVER_OPERATOR_BIN, "--domain", D(), "--mission", WriteMission("2 hold\n3 vx=0.3\n0.5 hold\n"),
           "--output-dir", (dir_ / "snapshots").string(), "--wait-for-vehicle", "20"},
          Sec("operator")));
  ASSERT_TRUE(op);
  ASSERT_EQ(op->Wait(60s).value_or(-1), 0) << op->LogTail() << vehicle->LogTail();
  EXPECT_GT(watch.max_wheel(), 1.0) << "the secured operator did not drive the vehicle";
  std::this_thread::sleep_for(300ms);
  bridge->Signal(SIGINT);
  ASSERT_EQ(bridge->Wait(20s).value_or(-1), 0) << bridge->LogTail();

  rover::mcap::Reader reader;
  ASSERT_TRUE(reader.Open(recording).ok()) << bridge->LogTail();
  rover::msg::VehicleStatePubSubType state_type;
  rover::msg::BodyTwistCommandPubSubType cmd_type;
  long states = 0, commands = 0, driving = 0;
  bool decode_failed = false;
  rover::mcap::ReadMessagesOptions options;
  options.topics = {"rt/rover/state", "rt/rover/cmd"};
  const auto read = reader.ReadMessages(options, [&](const rover::mcap::MessageView& view) {
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(view.message.data_size));
    std::memcpy(payload.data, view.message.data, view.message.data_size);
    payload.length = static_cast<std::uint32_t>(view.message.data_size);
    if (view.channel.topic == "rt/rover/state") {
      msg::VehicleState s;
      if (!state_type.deserialize(&payload, &s) || s.vehicle_id() != "rover1") return !(decode_failed = true);
      ++states;
      if (s.mode() == msg::MODE_DRIVING) ++driving;
    } else {
      msg::BodyTwistCommand c;
      if (!cmd_type.deserialize(&payload, &c) || c.vehicle_id() != "rover1") return !(decode_failed = true);
      ++commands;
    }
    return true;
  });
  ASSERT_TRUE(read.ok()) << read.ToString();
  EXPECT_FALSE(decode_failed) << "a recorded payload does not decode";
  // 5.5 s of mission at 50 Hz each; the first hold leaves the recorder's own handshake
  // with the operator 2 s.
  EXPECT_GT(states, 150);
  EXPECT_GT(commands, 150);
  EXPECT_GT(driving, 100);

  // Played back by a player enclave: the views go out, the commands stay in the file
  // (the role may not publish them), and the player says so.
  vehicle->Signal(SIGINT);
  ASSERT_EQ(vehicle->Wait(20s).value_or(-1), 0) << vehicle->LogTail();
  ASSERT_EQ(RunTool({ROVER_KEYSTORE_BIN, "create-enclave", keystore_, "player"}), 0);
  const long before = watch.count();
  // The player starts once the monitor's reader has matched: on a loaded machine the
  // secured handshake can outlast a good part of the 4 s recording.
  auto player =
      Process::Start(Cat({ROVER_BRIDGE_BIN, "play", recording, "--domain", D(), "--topic", "rt/rover/state",
                          "--topic", "rt/rover/cmd", "--wait-subscribers", "1", "--wait-timeout", "30"},
                         Sec("player")));
  ASSERT_TRUE(player);
  ASSERT_EQ(player->Wait(60s).value_or(-1), 0) << player->LogTail();
  EXPECT_GT(watch.count() - before, 100) << "the player enclave did not replay the state";
  const std::string log = ReadFile(player->log_path());
  EXPECT_NE(log.find("rt/rover/cmd: not played, the enclave's grant does not allow publishing it"),
            std::string::npos)
      << log;
  EXPECT_EQ(log.find("cannot create"), std::string::npos) << log;
}

// A stolen enclave, revoked after the theft: the thief's copy still holds the old
// (empty) CRL, so its own check passes, but every peer with the new CRL refuses it
// (Fast DDS checks the certificate against identity_crl). The revoked enclave itself
// no longer starts.
TEST_F(SecureStack, ARevokedEnclaveNeitherDrivesNorStarts) {
  ASSERT_EQ(RunTool({ROVER_KEYSTORE_BIN, "create-enclave", keystore_, "laptop", "--role", "operator"}), 0);
  const fs::path stolen = dir_ / "stolen";
  fs::create_directories(stolen / "enclaves");
  fs::copy(fs::path(keystore_) / "enclaves" / "laptop", stolen / "enclaves" / "laptop",
           fs::copy_options::recursive);
  std::string said;
  ASSERT_EQ(RunTool({ROVER_KEYSTORE_BIN, "revoke", keystore_, "laptop"}, &said), 0) << said;
  EXPECT_NE(said.find("revoked"), std::string::npos) << said;
  // status: the revoked one, the others with the default 90 days; exit 1 for the revoked.
  std::string status;
  EXPECT_EQ(RunTool({ROVER_KEYSTORE_BIN, "status", keystore_}, &status), 1) << status;
  EXPECT_NE(status.find("laptop: REVOKED, serial "), std::string::npos) << status;
  EXPECT_TRUE(
      std::regex_search(status, std::regex(R"(operator: ok, serial [0-9A-F]+, .* (89\.9|90\.0) days left)")))
      << status;
  EXPECT_NE(status.find("CRL: 1 revoked certificate(s)"), std::string::npos) << status;

  auto vehicle = Vehicle(Sec("vehicle"));
  auto monitor_participant = Participant("monitor");
  ASSERT_TRUE(vehicle && monitor_participant);
  StateWatch watch(*monitor_participant);
  ASSERT_TRUE(WaitUntil([&] { return watch.count() > 0; }, 20s)) << vehicle->LogTail();
  auto thief = Process::Start(
      Cat({ROVER_TEST_COMMANDER_BIN, "--domain", D(), "--vx", "0.5"}, Sec("laptop", stolen.string())));
  ASSERT_TRUE(thief);
  const long before = watch.count();
  ASSERT_TRUE(WaitUntil([&] { return watch.count() - before >= static_cast<long>(4 * kStateRateHz); }, 30s));
  EXPECT_TRUE(thief->Running()) << "the stolen copy passes its own (stale) check: " << thief->LogTail();
  EXPECT_EQ(watch.max_wheel(), 0.0) << "a revoked certificate drove the vehicle";

  auto revoked = Process::Start(Cat({ROVER_TEST_COMMANDER_BIN, "--domain", D()}, Sec("laptop")));
  ASSERT_EQ(revoked->Wait(20s).value_or(-1), 2) << revoked->LogTail();
  EXPECT_NE(ReadFile(revoked->log_path()).find("laptop/cert.pem: certificate revoked (serial"),
            std::string::npos)
      << revoked->LogTail();
  // The rotated enclave drives again.
  ASSERT_EQ(RunTool({ROVER_KEYSTORE_BIN, "create-enclave", keystore_, "laptop", "--role", "operator"}), 0);
  auto rotated =
      Process::Start(Cat({ROVER_TEST_COMMANDER_BIN, "--domain", D(), "--vx", "0.3"}, Sec("laptop")));
  ASSERT_TRUE(rotated);
  EXPECT_TRUE(WaitUntil([&] { return watch.max_wheel() > 0.5; }, 30s))
      << rotated->LogTail() << vehicle->LogTail();
}

// The vehicle's own credentials run out while it drives: it warns at start (fewer than
// 7 days left), stops with the wheels at zero when they expire, and exits 1 saying why.
TEST_F(SecureStack, CredentialsThatExpireWhileTheVehicleDrivesStopItWheelsFirst) {
  const auto now = std::chrono::system_clock::now();
  // Whole seconds, as the certificate holds it.
  const auto expiry = std::chrono::system_clock::from_time_t(std::chrono::system_clock::to_time_t(now + 10s));
  ASSERT_EQ(RunTool({ROVER_KEYSTORE_BIN, "create-enclave", keystore_, "rover1/vehicle", "--not-before",
                     Utc(now - 60s), "--not-after", Utc(expiry)}),
            0);
  auto vehicle = Vehicle(Sec("rover1/vehicle"));
  auto monitor_participant = Participant("monitor");
  ASSERT_TRUE(vehicle && monitor_participant);
  StateWatch watch(*monitor_participant);
  auto commander =
      Process::Start(Cat({ROVER_TEST_COMMANDER_BIN, "--domain", D(), "--vx", "0.3"}, Sec("operator")));
  ASSERT_TRUE(commander);
  ASSERT_TRUE(WaitUntil([&] { return watch.last_wheel() > 0.5; }, 20s)) << vehicle->LogTail();
  EXPECT_LT(std::chrono::system_clock::now(), expiry) << "drove too late to see the expiry";
  const auto code = vehicle->Wait(30s);
  ASSERT_TRUE(code.has_value()) << "the vehicle outlived its credentials: " << vehicle->LogTail();
  EXPECT_GE(std::chrono::system_clock::now(), expiry);
  EXPECT_EQ(*code, 1) << vehicle->LogTail();
  const std::string log = ReadFile(vehicle->log_path());
  EXPECT_NE(log.find("the certificate of enclave 'rover1/vehicle' expires on"), std::string::npos) << log;
  EXPECT_NE(log.find("the certificate of enclave 'rover1/vehicle' expired at"), std::string::npos) << log;
  EXPECT_NE(log.find("wheels at zero"), std::string::npos) << log;
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(watch.last_wheel(), 0.0) << "the last state the vehicle sent still commanded the wheels";
}

TEST_F(SecureStack, RoguePeersNeitherDriveNorReadState) {
  auto vehicle = Vehicle(Sec("vehicle"));
  ASSERT_TRUE(vehicle);
  auto monitor_participant = Participant("monitor");
  ASSERT_TRUE(monitor_participant);
  StateWatch watch(*monitor_participant);
  ASSERT_TRUE(WaitUntil([&] { return watch.count() > 0; }, 20s)) << vehicle->LogTail();

  // Rogue 1: an unsecured Fast DDS participant on the same domain, in this process.
  auto rogue = Participant("");
  ASSERT_TRUE(rogue);
  auto cmd_vel_created =
      dds::Writer<geometry_msgs::msg::dds_::Twist_PubSubType>::Create(*rogue, topics::kCmdVel);
  ASSERT_TRUE(cmd_vel_created.ok()) << cmd_vel_created.status().message();
  auto rover_cmd_created = dds::Writer<msg::BodyTwistCommandPubSubType>::Create(*rogue, topics::kRoverCmd);
  ASSERT_TRUE(rover_cmd_created.ok()) << rover_cmd_created.status().message();
  auto cmd_vel = std::move(cmd_vel_created).value();
  auto rover_cmd = std::move(rover_cmd_created).value();
  StateWatch rogue_watch(*rogue);
  // Rogue 2: the Cyclone DDS peer, also publishing both command topics.
#ifdef ROVER_CYCLONE_PEER_BIN
  auto cyclone =
      Process::Start({ROVER_CYCLONE_PEER_BIN, D(), "rover1", "0.5", "5", "--also-rover-cmd"},
                     ProcessOptions{"", {std::string("CYCLONEDDS_URI=file://") + ROVER_CYCLONE_CONFIG}, {}});
  ASSERT_TRUE(cyclone);
#endif
  watch.ResetMax();
  const long before = watch.count();
  msg::BodyTwistCommand cmd;
  cmd.vehicle_id("rover1");
  cmd.operator_id("rogue");
  cmd.enable(true);
  cmd.twist().linear_mps().x(0.5);
  geometry_msgs::msg::dds_::Twist_ twist;
  twist.linear().x(0.5);
  uint64_t seq = static_cast<uint64_t>(std::chrono::system_clock::now().time_since_epoch().count());
  for (int i = 0; i < 250; ++i) {  // 5 s at 50 Hz
    cmd.seq(++seq);
    cmd.stamp_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(
                     std::chrono::system_clock::now().time_since_epoch())
                     .count());
    rover_cmd->Write(cmd);
    cmd_vel->Write(twist);
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_GT(watch.count() - before, 150) << "the secured monitor must keep seeing state";
  EXPECT_EQ(watch.max_wheel(), 0.0) << "a rogue command moved a wheel";
  EXPECT_EQ(rogue_watch.count(), 0) << "the unsecured participant read state";
  EXPECT_EQ(cmd_vel->MatchedReaders() + rover_cmd->MatchedReaders(), 0);
#ifdef ROVER_CYCLONE_PEER_BIN
  const auto code = cyclone->Wait(20s);
  ASSERT_TRUE(code.has_value()) << cyclone->LogTail();
  const std::string log = ReadFile(cyclone->log_path());
  std::smatch m;
  ASSERT_TRUE(std::regex_search(log, m, std::regex(R"(summary states=(\d+))"))) << cyclone->LogTail();
  EXPECT_EQ(m[1], "0") << "the Cyclone DDS peer read state";
  EXPECT_EQ(*code, 1) << cyclone->LogTail();
#endif
  EXPECT_EQ(watch.max_wheel(), 0.0) << "a rogue command moved a wheel";

  // Positive control: the secured operator identity does drive this vehicle.
  auto commander =
      Process::Start(Cat({ROVER_TEST_COMMANDER_BIN, "--domain", D(), "--vx", "0.3"}, Sec("operator")));
  EXPECT_TRUE(WaitUntil([&] { return watch.last_wheel() > 1.0; }, 20s)) << commander->LogTail();
}

// An e-stop engaged by the secured operator stays engaged against a rogue's clear (a
// newer seq, the same operator_id, and commands to drive); the operator's own clear
// then releases it, which shows the rogue's would have, had it been authorised.
TEST_F(SecureStack, ARogueCannotClearAnEstop) {
  auto vehicle = Vehicle(Sec("vehicle"));
  auto monitor_participant = Participant("monitor");
  ASSERT_TRUE(vehicle && monitor_participant);
  StateWatch watch(*monitor_participant);
  ASSERT_TRUE(WaitUntil([&] { return watch.count() > 0; }, 20s)) << vehicle->LogTail();
  // Each one-shot operator authenticates anew; on a loaded machine, with a rogue's
  // handshakes failing beside it, that takes longer than the 5 s default wait.
  const auto estop_once = [&](const char* flag) {
    return Process::Start(
        Cat({ROVER_OPERATOR_BIN, "--domain", D(), flag, "--estop-timeout", "20"}, Sec("operator")));
  };
  auto engage = estop_once("--estop");
  ASSERT_EQ(engage->Wait(30s).value_or(-1), 0) << engage->LogTail();
  ASSERT_TRUE(WaitUntil([&] { return watch.last_mode() == msg::MODE_ESTOP; }, 10s));

  auto rogue = Participant("");
  ASSERT_TRUE(rogue);
  auto estop_created = dds::Writer<msg::EmergencyStopPubSubType>::Create(*rogue, topics::kEstop);
  auto cmd_created = dds::Writer<msg::BodyTwistCommandPubSubType>::Create(*rogue, topics::kRoverCmd);
  ASSERT_TRUE(estop_created.ok() && cmd_created.ok());
  auto estop = std::move(estop_created).value();
  auto cmd_writer = std::move(cmd_created).value();
  const auto now_ns = [] {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::system_clock::now().time_since_epoch())
        .count();
  };
  msg::EmergencyStop clear;
  clear.vehicle_id("rover1");
  clear.operator_id("operator");
  clear.engaged(false);
  clear.reason("rogue clear");
  msg::BodyTwistCommand cmd;
  cmd.vehicle_id("rover1");
  cmd.operator_id("operator");
  cmd.enable(true);
  cmd.twist().linear_mps().x(0.5);
  auto seq = static_cast<uint64_t>(now_ns());
  watch.ResetMax();
  for (int i = 0; i < 150; ++i) {  // 3 s at 50 Hz
    clear.seq(++seq);
    clear.stamp_ns(now_ns());
    cmd.seq(seq);
    cmd.stamp_ns(now_ns());
    estop->Write(clear);
    cmd_writer->Write(cmd);
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_EQ(watch.last_mode(), msg::MODE_ESTOP) << "a rogue cleared the e-stop";
  EXPECT_EQ(watch.max_wheel(), 0.0);
  EXPECT_EQ(estop->MatchedReaders(), 0);

  auto release = estop_once("--clear-estop");
  ASSERT_EQ(release->Wait(30s).value_or(-1), 0) << release->LogTail();
  EXPECT_TRUE(WaitUntil([&] { return watch.last_mode() != msg::MODE_ESTOP; }, 10s))
      << "the operator's own clear did not release it";
}

TEST_F(SecureStack, WithoutPublishPermissionOrFromAnotherCaNothingDrives) {
  auto vehicle = Vehicle(Sec("vehicle"));
  auto monitor_participant = Participant("monitor");
  ASSERT_TRUE(vehicle && monitor_participant);
  StateWatch watch(*monitor_participant);
  ASSERT_TRUE(WaitUntil([&] { return watch.count() > 0; }, 20s)) << vehicle->LogTail();

  // A valid identity whose permissions do not allow rt/rover/cmd (the monitor role):
  // access control refuses its writer, so it cannot even publish.
  auto spectator =
      Process::Start(Cat({ROVER_TEST_COMMANDER_BIN, "--domain", D(), "--vx", "0.5"}, Sec("monitor")));
  ASSERT_TRUE(spectator);
  const auto code = spectator->Wait(20s);
  ASSERT_TRUE(code.has_value()) << spectator->LogTail();
  EXPECT_EQ(*code, 1) << spectator->LogTail();
  EXPECT_NE(ReadFile(spectator->log_path()).find("cannot create a writer on rt/rover/cmd"), std::string::npos)
      << spectator->LogTail();

  // A grant whose publish list is a wildcard over rt/rover/*: Fast DDS's access
  // control takes the deny rule first, so rt/rover/cmd stays refused.
  ASSERT_EQ(RunTool({ROVER_KEYSTORE_BIN, "create-enclave", keystore_, "wildcard", "--role", "monitor",
                     "--publish", "rt/rover/*"}),
            0);
  auto wildcard =
      Process::Start(Cat({ROVER_TEST_COMMANDER_BIN, "--domain", D(), "--vx", "0.5"}, Sec("wildcard")));
  ASSERT_TRUE(wildcard);
  EXPECT_EQ(wildcard->Wait(20s).value_or(-1), 1) << wildcard->LogTail();
  EXPECT_NE(ReadFile(wildcard->log_path()).find("cannot create a writer on rt/rover/cmd"), std::string::npos)
      << wildcard->LogTail();

  // An operator and a probe whose identities come from another keystore's CAs.
  const std::string other = (dir_ / "other").string();
  ASSERT_EQ(RunTool({ROVER_KEYSTORE_BIN, "init", other}), 0);
  ASSERT_EQ(RunTool({ROVER_KEYSTORE_BIN, "create-enclave", other, "operator"}), 0);
  ASSERT_EQ(RunTool({ROVER_KEYSTORE_BIN, "create-enclave", other, "monitor"}), 0);
  watch.ResetMax();
  const long before = watch.count();
  auto foreign =
      Process::Start(Cat({ROVER_TEST_COMMANDER_BIN, "--domain", D(), "--vx", "0.5"}, Sec("operator", other)));
  auto probe =
      Process::Start(Cat({ROVER_STATE_PROBE_BIN, "--domain", D(), "--duration", "5"}, Sec("monitor", other)));
  ASSERT_TRUE(foreign && probe);
  const auto probe_code = probe->Wait(30s);
  ASSERT_TRUE(probe_code.has_value()) << probe->LogTail();
  EXPECT_EQ(*probe_code, 0) << "the foreign probe ran its 5 s (its own keystore is consistent): "
                            << probe->LogTail();
  EXPECT_TRUE(foreign->Running()) << "the foreign operator runs (its own keystore is consistent)"
                                  << foreign->LogTail();
  EXPECT_GT(watch.count() - before, 150);
  EXPECT_EQ(watch.max_wheel(), 0.0) << "an identity from another CA drove the vehicle";
  EXPECT_EQ(ReadFile(probe->log_path()).find("state "), std::string::npos)
      << "an identity from another CA read state: " << probe->LogTail();
}

TEST_F(SecureStack, CertificateThatExpiredWhileRunningIsRejectedByPeers) {
  // Fast DDS refuses to create a participant on an expired identity, so the only way
  // to meet a peer with an expired certificate is a participant that outlives it: an
  // operator whose certificate and grant end a few seconds from now.
  const auto now = std::chrono::system_clock::now();
  const auto expiry = now + 4s;
  ASSERT_EQ(RunTool({ROVER_KEYSTORE_BIN, "create-enclave", keystore_, "shortlived", "--role", "operator",
                     "--not-before", Utc(now - 60s), "--not-after", Utc(expiry)}),
            0);
  auto commander =
      Process::Start(Cat({ROVER_TEST_COMMANDER_BIN, "--domain", D(), "--vx", "0.5"}, Sec("shortlived")));
  ASSERT_TRUE(commander);
  std::this_thread::sleep_until(expiry + 1500ms);
  ASSERT_TRUE(commander->Running()) << commander->LogTail();
  // Now the vehicle (and a monitor) join and meet the expired operator.
  auto vehicle = Vehicle(Sec("vehicle"));
  auto monitor_participant = Participant("monitor");
  ASSERT_TRUE(vehicle && monitor_participant);
  StateWatch watch(*monitor_participant);
  ASSERT_TRUE(WaitUntil([&] { return watch.count() > 0; }, 20s)) << vehicle->LogTail();
  // Four seconds of states (the commander keeps sending all the while).
  const long before = watch.count();
  EXPECT_TRUE(WaitUntil([&] { return watch.count() - before >= static_cast<long>(4 * kStateRateHz); }, 30s));
  EXPECT_EQ(watch.max_wheel(), 0.0) << "an operator with an expired certificate drove the vehicle";
  // And it can no longer start with it: exit 2, naming the file.
  auto again = Process::Start(Cat({ROVER_TEST_COMMANDER_BIN, "--domain", D()}, Sec("shortlived")));
  ASSERT_EQ(again->Wait(20s).value_or(-1), 2) << again->LogTail();
  EXPECT_NE(ReadFile(again->log_path()).find("shortlived/cert.pem: certificate expired"), std::string::npos)
      << again->LogTail();
}

TEST_F(SecureStack, BadOwnCredentialsExitTwoNamingTheFile) {
  // Expired certificate (and grant).
  ASSERT_EQ(RunTool({ROVER_KEYSTORE_BIN, "create-enclave", keystore_, "expired", "--role", "vehicle",
                     "--not-before", "2020-01-01T00:00:00", "--not-after", "2020-02-01T00:00:00"}),
            0);
  std::string log;
  auto vehicle = Vehicle(Sec("expired"));
  ASSERT_EQ(vehicle->Wait(20s).value_or(-1), 2) << vehicle->LogTail();
  log = ReadFile(vehicle->log_path());
  EXPECT_NE(log.find("enclaves/expired/cert.pem: certificate expired on 2020-02-01"), std::string::npos)
      << log;

  // The same through the ROS 2 environment variables.
  auto by_env = Process::Start(
      {ROVER_VEHICLE_BIN, "--domain", D(), "--course", "flat"},
      ProcessOptions{"",
                     {"ROS_SECURITY_ENABLE=true", "ROS_SECURITY_STRATEGY=Enforce",
                      "ROS_SECURITY_KEYSTORE=" + keystore_, "ROS_SECURITY_ENCLAVE_OVERRIDE=expired"},
                     {}});
  ASSERT_EQ(by_env->Wait(20s).value_or(-1), 2) << by_env->LogTail();
  EXPECT_NE(ReadFile(by_env->log_path()).find("cert.pem: certificate expired"), std::string::npos);

  // Tampered permissions: the signature no longer verifies.
  const std::string permissions = keystore_ + "/enclaves/operator/permissions.p7s";
  std::string text = ReadFile(permissions);
  const auto at = text.find("<topic>rt/rover/state</topic>");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 29, "<topic>*</topic>             ");
  std::ofstream(permissions) << text;
  auto op = Process::Start(Cat({ROVER_OPERATOR_BIN, "--domain", D(), "--idle"}, Sec("operator")));
  ASSERT_EQ(op->Wait(20s).value_or(-1), 2) << op->LogTail();
  EXPECT_NE(ReadFile(op->log_path()).find("operator/permissions.p7s: signature does not verify"),
            std::string::npos)
      << op->LogTail();

  // A tampered governance (discovery in clear text): the signature no longer verifies.
  const std::string governance = keystore_ + "/enclaves/recorder/governance.p7s";
  text = ReadFile(governance);
  const auto protection = text.find("<discovery_protection_kind>ENCRYPT");
  ASSERT_NE(protection, std::string::npos);
  text.replace(protection, 34, "<discovery_protection_kind>NONE   ");
  std::ofstream(governance) << text;
  auto tampered = Process::Start(
      Cat({ROVER_BRIDGE_BIN, "record", "--domain", D(), "-o", (dir_ / "t.mcap").string()}, Sec("recorder")));
  ASSERT_EQ(tampered->Wait(20s).value_or(-1), 2) << tampered->LogTail();
  EXPECT_NE(ReadFile(tampered->log_path()).find("recorder/governance.p7s: signature does not verify"),
            std::string::npos)
      << tampered->LogTail();
  EXPECT_FALSE(fs::exists(dir_ / "t.mcap"));

  // A missing enclave, a missing keystore, Permissive: usage errors, never an unsecured start.
  auto recorder = Process::Start(
      Cat({ROVER_BRIDGE_BIN, "record", "--domain", D(), "-o", (dir_ / "x.mcap").string()}, Sec("nobody")));
  EXPECT_EQ(recorder->Wait(20s).value_or(-1), 2) << recorder->LogTail();
  EXPECT_NE(ReadFile(recorder->log_path()).find("enclaves/nobody: missing enclave directory"),
            std::string::npos);
  auto permissive = Process::Start(
      {ROVER_VEHICLE_BIN, "--domain", D()},
      ProcessOptions{"",
                     {"ROS_SECURITY_ENABLE=true", "ROS_SECURITY_STRATEGY=Permissive",
                      "ROS_SECURITY_KEYSTORE=" + keystore_, "ROS_SECURITY_ENCLAVE_OVERRIDE=vehicle"},
                     {}});
  EXPECT_EQ(permissive->Wait(20s).value_or(-1), 2) << permissive->LogTail();
  auto no_keystore = Process::Start({ROVER_VEHICLE_BIN, "--domain", D(), "--security-enclave", "vehicle"});
  EXPECT_EQ(no_keystore->Wait(20s).value_or(-1), 2) << no_keystore->LogTail();
}

/// `text` as CDR serialises a string field (little-endian length with the NUL, then
/// the bytes): found only where a sample's payload carries it, not inside a longer
/// string such as the participant name "rover-operator/<text>".
std::string CdrString(const std::string& text) {
  const auto n = static_cast<std::uint32_t>(text.size() + 1);
  std::string out;
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((n >> (8 * i)) & 0xff));
  return out + text;
}

/// Captures IPv4/UDP datagrams on the loopback interface (AF_PACKET: needs
/// CAP_NET_RAW) and counts those to the domain's ports, those holding `marker`
/// anywhere, those holding it as a payload's string field, those naming one of the
/// contract's types (only endpoint discovery carries those), and those naming a topic
/// outside the authentication handshake (whose messages carry the permissions
/// documents, and so topic names, in clear text, signed, as the standard has it; they
/// come from the stateless message writer, entity id 00 02 01 c3).
class LoopbackCapture {
 public:
  LoopbackCapture(std::string marker, int domain)
      : marker_(std::move(marker)), payload_marker_(CdrString(marker_)), domain_(domain) {
    fd_ = ::socket(AF_PACKET, SOCK_DGRAM, htons(ETH_P_IP));
    if (fd_ < 0) return;
    sockaddr_ll addr{};
    addr.sll_family = AF_PACKET;
    addr.sll_protocol = htons(ETH_P_IP);
    addr.sll_ifindex = static_cast<int>(if_nametoindex("lo"));
    timeval tv{0, 100000};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
      ::close(fd_);
      fd_ = -1;
      return;
    }
    thread_ = std::thread([this] { Loop(); });
  }
  ~LoopbackCapture() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
    if (fd_ >= 0) ::close(fd_);
  }
  [[nodiscard]] bool ok() const { return fd_ >= 0; }
  [[nodiscard]] long domain_datagrams() const { return domain_datagrams_.load(); }
  [[nodiscard]] long with_marker() const { return with_marker_.load(); }
  [[nodiscard]] long with_payload_marker() const { return with_payload_marker_.load(); }
  [[nodiscard]] long with_type_name() const { return with_type_name_.load(); }
  [[nodiscard]] long with_topic_name() const { return with_topic_name_.load(); }

 private:
  void Loop() {
    std::vector<unsigned char> buf(65536);
    // Fast DDS's ports for a domain: 7400 + 250 * domain + [0, 250).
    const int base = 7400 + 250 * domain_;
    while (!stop_.load()) {
      const ssize_t n = ::recv(fd_, buf.data(), buf.size(), 0);
      if (n < static_cast<ssize_t>(sizeof(iphdr) + 8)) continue;
      const auto* ip = reinterpret_cast<const iphdr*>(buf.data());
      if (ip->version != 4 || ip->protocol != IPPROTO_UDP) continue;
      const std::size_t ihl = static_cast<std::size_t>(ip->ihl) * 4;
      if (static_cast<std::size_t>(n) < ihl + 8) continue;
      const int dport = (buf[ihl + 2] << 8) | buf[ihl + 3];
      if (dport < base || dport >= base + 250) continue;
      domain_datagrams_.fetch_add(1);
      const std::string payload(reinterpret_cast<const char*>(buf.data() + ihl + 8),
                                static_cast<std::size_t>(n) - ihl - 8);
      if (payload.find(marker_) != std::string::npos) with_marker_.fetch_add(1);
      if (payload.find(payload_marker_) != std::string::npos) with_payload_marker_.fetch_add(1);
      if (payload.find("rover::msg::") != std::string::npos) with_type_name_.fetch_add(1);
      static const std::string kStatelessWriter("\x00\x02\x01\xc3", 4);
      if (payload.find("rt/rover/") != std::string::npos &&
          payload.find(kStatelessWriter) == std::string::npos)
        with_topic_name_.fetch_add(1);
    }
  }

  std::string marker_;
  std::string payload_marker_;
  int domain_;
  int fd_ = -1;
  std::atomic<bool> stop_{false};
  std::atomic<long> domain_datagrams_{0};
  std::atomic<long> with_marker_{0};
  std::atomic<long> with_payload_marker_{0};
  std::atomic<long> with_type_name_{0};
  std::atomic<long> with_topic_name_{0};
  std::thread thread_;
};

/// Fast DDS's shared-memory files now (/dev/shm/fastrtps_*): how many exist and how
/// many hold `needle`.
std::pair<int, int> ShmFilesHolding(const std::string& needle) {
  int files = 0, holding = 0;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator("/dev/shm", ec)) {
    if (entry.path().filename().string().rfind("fastrtps_", 0) != 0 || !entry.is_regular_file(ec)) continue;
    ++files;
    if (ReadFile(entry.path().string()).find(needle) != std::string::npos) ++holding;
  }
  return {files, holding};
}

TEST_F(SecureStack, OperatorIdMarkerIsOnTheWireOnlyWhenUnsecured) {
  const std::string marker = "ZQX-roverlink-marker-" + D();
  const std::string mission = WriteMission("0.3 hold\n2.5 vx=0.2\n0.3 hold\n");
  for (const bool secured : {false, true}) {
    SCOPED_TRACE(secured ? "secured" : "unsecured");
    LoopbackCapture capture(marker, domain_);
    if (!capture.ok())
      GTEST_SKIP() << "no raw socket (needs CAP_NET_RAW, e.g. root): " << std::strerror(errno);
    auto vehicle = Vehicle(Cat({"--no-shm"}, secured ? Sec("vehicle") : std::vector<std::string>{}));
    auto op = Process::Start(
        Cat({ROVER_OPERATOR_BIN, "--domain", D(), "--no-shm", "--operator-id", marker, "--mission", mission,
             "--output-dir", (dir_ / "snap").string(), "--wait-for-vehicle", "20"},
            secured ? Sec("operator") : std::vector<std::string>{}));
    ASSERT_TRUE(vehicle && op);
    ASSERT_EQ(op->Wait(60s).value_or(-1), 0) << op->LogTail() << vehicle->LogTail();
    EXPECT_EQ(vehicle->Stop(), 0) << vehicle->LogTail();
    std::printf(
        "%s run: %ld UDP datagrams of the domain on lo, %ld with the marker (%ld as a payload string), "
        "%ld naming a type, %ld a topic outside the handshake\n",
        secured ? "secured" : "unsecured", capture.domain_datagrams(), capture.with_marker(),
        capture.with_payload_marker(), capture.with_type_name(), capture.with_topic_name());
    // Both runs put a lot of DDS traffic on loopback; only the unsecured one shows the
    // marker in the commands' payloads and the type names of endpoint discovery.
    EXPECT_GT(capture.domain_datagrams(), 200);
    if (secured) {
      EXPECT_EQ(capture.with_marker(), 0) << "the marker crossed the wire in clear text";
      EXPECT_EQ(capture.with_type_name(), 0) << "endpoint discovery named a type in clear text";
      EXPECT_EQ(capture.with_topic_name(), 0) << "a topic name crossed the wire outside the handshake";
    } else {
      EXPECT_GT(capture.with_payload_marker(), 100) << "the capture did not see the commands";
      EXPECT_GT(capture.with_type_name(), 0) << "the capture did not see endpoint discovery";
      EXPECT_GT(capture.with_topic_name(), 0) << "the capture did not see endpoint discovery's topics";
    }
  }
}

// The same over shared memory (the default between processes on one host): while the
// mission runs, Fast DDS's /dev/shm files hold the marker as a payload string only in
// the unsecured run.
TEST_F(SecureStack, OperatorIdMarkerIsInNoSharedMemoryFileWhenSecured) {
  const std::string marker = "ZQS-roverlink-shm-" + D();
  const std::string needle = CdrString(marker);
  const std::string mission = WriteMission("0.3 hold\n3 vx=0.2\n0.3 hold\n");
  for (const bool secured : {false, true}) {
    SCOPED_TRACE(secured ? "secured" : "unsecured");
    auto vehicle = Vehicle(secured ? Sec("vehicle") : std::vector<std::string>{});
    auto op =
        Process::Start(Cat({ROVER_OPERATOR_BIN, "--domain", D(), "--operator-id", marker, "--mission",
                            mission, "--output-dir", (dir_ / "snap").string(), "--wait-for-vehicle", "20"},
                           secured ? Sec("operator") : std::vector<std::string>{}));
    ASSERT_TRUE(vehicle && op);
    int files = 0, holding = 0, scans = 0;
    while (op->Running()) {
      const auto [f, h] = ShmFilesHolding(needle);
      files = std::max(files, f);
      holding = std::max(holding, h);
      ++scans;
      std::this_thread::sleep_for(200ms);
    }
    ASSERT_EQ(op->Wait(10s).value_or(-1), 0) << op->LogTail() << vehicle->LogTail();
    EXPECT_EQ(vehicle->Stop(), 0) << vehicle->LogTail();
    std::printf("%s run: %d scans, up to %d fastrtps_* files in /dev/shm, up to %d with the marker\n",
                secured ? "secured" : "unsecured", scans, files, holding);
    EXPECT_GT(files, 0) << "no shared-memory transport in use";
    if (secured) {
      EXPECT_EQ(holding, 0) << "the marker is in shared memory in clear text";
    } else {
      EXPECT_GT(holding, 0) << "the scan did not see the commands";
    }
  }
}

// On a secured domain a client certificate is client authentication too, and clients
// may publish only what the server's enclave may.
TEST_F(SecureStack, TheLiveServerTakesClientCertificatesAndOnlyGrantedPublishTopics) {
  ASSERT_EQ(RunTool({ROVER_KEYSTORE_BIN, "create-enclave", keystore_, "live"}), 0);
  // Clients may publish only what the enclave may: the live role may not publish
  // rt/cmd_vel (exit 2 naming the cure).
  auto ungranted =
      Process::Start(Cat({ROVER_BRIDGE_BIN, "live", "--domain", D(), "--port", "0", "--token-file",
                          (dir_ / "t.token").string(), "--allow-publish", "rt/cmd_vel"},
                         Sec("live")));
  ASSERT_EQ(ungranted->Wait(30s).value_or(-1), 2) << ungranted->LogTail();
  EXPECT_NE(ReadFile(ungranted->log_path())
                .find("--allow-publish rt/cmd_vel: the enclave 'live' may not publish it"),
            std::string::npos)
      << ungranted->LogTail();
  // A client certificate is client authentication too: the same options then start
  // (on an enclave whose grant names what its clients may publish).
  ASSERT_TRUE(MakeTlsCa(dir_.string(), "client_ca") && MakeTlsLeaf(dir_.string(), "server", "client_ca"));
  ASSERT_EQ(RunTool({ROVER_KEYSTORE_BIN, "create-enclave", keystore_, "driving_live", "--role", "live",
                     "--also-publish", "rt/cmd_vel"}),
            0);
  auto mutual = Process::Start(
      Cat({ROVER_BRIDGE_BIN, "live", "--domain", D(), "--port", "0", "--allow-publish", "rt/cmd_vel",
           "--tls-cert", (dir_ / "server.pem").string(), "--tls-key", (dir_ / "server.key").string(),
           "--tls-client-ca", (dir_ / "client_ca.pem").string()},
          Sec("driving_live")));
  EXPECT_TRUE(WaitForLogMatch(*mutual, R"(wss://127\.0\.0\.1:[0-9]+)", 30s)) << mutual->LogTail();
  EXPECT_EQ(mutual->Stop(), 0) << mutual->LogTail();
}

// The live WebSocket server on a secured domain is no side door: clients that could
// publish, or a server reachable from the network, need client authentication (exit 2
// otherwise); with --token-file, Foxglove's own client (tests/interop/ws_client) gets
// HTTP 401 without the token or with a wrong one, 403 from another site's page, and the
// vehicle's state with the token.
TEST_F(SecureStack, TheLiveServerOnASecuredDomainAsksForItsTokenAndRefusesOtherSites) {
  ASSERT_EQ(RunTool({ROVER_KEYSTORE_BIN, "create-enclave", keystore_, "live"}), 0);
  const std::vector<std::pair<std::vector<std::string>, std::string>> unauthenticated = {
      {{"--allow-publish", "rt/cmd_vel"}, "--allow-publish on a secured domain needs client authentication"},
      {{"--address", "0.0.0.0"}, "--address 0.0.0.0 on a secured domain needs client authentication"}};
  for (const auto& [extra, says] : unauthenticated) {
    auto refused = Process::Start(
        Cat(Cat({ROVER_BRIDGE_BIN, "live", "--domain", D(), "--port", "0"}, extra), Sec("live")));
    ASSERT_EQ(refused->Wait(30s).value_or(-1), 2) << refused->LogTail();
    EXPECT_NE(ReadFile(refused->log_path()).find(says), std::string::npos) << refused->LogTail();
  }
  if (!fs::exists(fs::path(ROVER_WS_CLIENT_DIR) / "node_modules")) {
    if (std::getenv("CI") != nullptr) FAIL() << "node_modules missing: scripts/setup-node.sh";
    GTEST_SKIP() << "node_modules missing in " << ROVER_WS_CLIENT_DIR;
  }
  const std::string token_file = (dir_ / "live.token").string();
  auto vehicle = Vehicle(Sec("vehicle"));
  // An operator's commands exist on the domain, but the live role reads the views only.
  auto commander =
      Process::Start(Cat({ROVER_TEST_COMMANDER_BIN, "--domain", D(), "--vx", "0.2"}, Sec("operator")));
  auto live = Process::Start(Cat(
      {ROVER_BRIDGE_BIN, "live", "--domain", D(), "--port", "0", "--no-scene", "--token-file", token_file},
      Sec("live")));
  const auto printed = WaitForLogMatch(*live, R"(ws://127\.0\.0\.1:[0-9]+/\?token=[0-9a-f]{64})", 30s);
  ASSERT_TRUE(printed) << live->LogTail();
  const std::string url = printed->substr(0, printed->find("/?token="));
  const std::string token = printed->substr(printed->find("=") + 1);
  EXPECT_EQ(ReadFile(token_file), token + "\n");
  EXPECT_EQ(fs::status(token_file).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write);

  // One Foxglove client run: its exit code and its JSON.
  const auto client = [&](const std::string& client_url, const std::vector<std::string>& extra) {
    const std::string out = (dir_ / ("ws_" + std::to_string(std::rand()) + ".json")).string();
    std::vector<std::string> argv = {"/usr/bin/env",
                                     "node",
                                     std::string(ROVER_WS_CLIENT_DIR) + "/ws_client.mjs",
                                     "--url",
                                     client_url,
                                     "--mode",
                                     "watch",
                                     "--topics",
                                     "rt/rover/state",
                                     "--seconds",
                                     "2",
                                     "--out",
                                     out};
    argv.insert(argv.end(), extra.begin(), extra.end());
    auto p = Process::Start(argv);
    const int code = p->Wait(60s).value_or(-1);
    return std::make_pair(code, ReadFile(out));
  };
  const auto no_token = client(url, {});
  EXPECT_EQ(no_token.first, 1);
  EXPECT_NE(no_token.second.find("401"), std::string::npos) << no_token.second;
  const auto wrong = client(url + "/?token=" + std::string(64, '0'), {});
  EXPECT_EQ(wrong.first, 1);
  EXPECT_NE(wrong.second.find("401"), std::string::npos) << wrong.second;
  const auto cross_site = client(*printed, {"--origin", "https://evil.example"});
  EXPECT_EQ(cross_site.first, 1);
  EXPECT_NE(cross_site.second.find("403"), std::string::npos) << cross_site.second;
  // With the token: the vehicle's secured state, decoded. (Retried while the vehicle
  // is still being discovered.)
  std::pair<int, std::string> right;
  ASSERT_TRUE(WaitUntil(
      [&] {
        right = client(*printed, {"--wait-topics", "rt/rover/state"});
        const auto j = nlohmann::json::parse(right.second, nullptr, false);
        if (right.first != 0 || j.is_discarded() || !j.contains("stats")) return false;
        const auto& state = j["stats"]["rt/rover/state"];
        std::printf("with the token: %d states decoded in 2 s\n", state.value("count", 0));
        return state.value("count", 0) > 0 && state.value("decodeErrors", 1) == 0;
      },
      60s, 1s))
      << right.second << "\n"
      << live->LogTail();
  const std::string log = ReadFile(live->log_path());
  EXPECT_NE(log.find("refused a connection from 127.0.0.1"), std::string::npos) << log;
  EXPECT_EQ(log.find(token, log.find(*printed) + printed->size()), std::string::npos)
      << "the token is printed once, in the URL, and nowhere else";
  EXPECT_NE(log.find("not subscribing rt/rover/cmd: the enclave's grant does not allow it"),
            std::string::npos)
      << log;
  EXPECT_EQ(log.find("cannot create a reader"), std::string::npos) << log;
}

}  // namespace
}  // namespace rover::testing
