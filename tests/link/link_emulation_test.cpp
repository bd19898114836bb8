// The emulated link (rover-link-emulator, docs/LINKS.md) measured between two hosts
// (network namespaces, support/netns.hpp), an emulator on each: the radio's round trip
// and order, its loss each way, its rate under a saturating stream, cuts by signal and
// by schedule, Wi-Fi's round trip, the cost of the delay being applied in userspace, and
// the host left as it was. Root; skipped without. The command line needs no root.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "command.hpp"
#include "emulated_link.hpp"
#include "netns.hpp"
#include "process.hpp"

namespace rover::testing {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

constexpr int kPort = 9000;

std::int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// The round trips [ms] of the replied pings, in order of sending.
std::vector<double> RoundTripsMs(const json& ping) {
  std::vector<double> rtt;
  const auto& sent = ping.at("send_ns");
  const auto& got = ping.at("recv_ns");
  for (std::size_t i = 0; i < sent.size(); ++i) {
    if (got[i].get<std::int64_t>() != 0)
      rtt.push_back(static_cast<double>(got[i].get<std::int64_t>() - sent[i].get<std::int64_t>()) / 1e6);
  }
  return rtt;
}

// The q-quantile (0..1) of `v`, nearest rank.
double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto at = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(at, v.size() - 1)];
}

// The command line: no root needed.
std::pair<int, std::string> Emulator(const std::string& args) {
  const CommandResult r = RunCommand(LinkEmulatorBinary() + " " + args + " 2>&1");
  return {r.exit_code, r.output};
}

TEST(LinkEmulatorCli, HelpUsageErrorsAndTheMessageThatNamesTheFlag) {
  const auto [help_code, help] = Emulator("--help");
  EXPECT_EQ(help_code, 0);
  EXPECT_NE(help.find("--profile"), std::string::npos) << help;
  EXPECT_NE(help.find("wifi, radio, cut"), std::string::npos) << help;
  const auto [bogus_code, bogus] = Emulator("--bogus");
  EXPECT_EQ(bogus_code, 2) << bogus;
  const auto [loss_code, loss] = Emulator("--profile radio --loss 2");
  EXPECT_EQ(loss_code, 2);
  EXPECT_NE(loss.find("--loss 2: the loss is a probability in [0, 1]"), std::string::npos) << loss;
  const auto [profile_code, profile] = Emulator("--profile lte");
  EXPECT_EQ(profile_code, 2);
  EXPECT_NE(profile.find("no such profile (wifi, radio, cut)"), std::string::npos) << profile;
  const auto [jitter_code, jitter] = Emulator("--delay-ms 10 --jitter-ms 20");
  EXPECT_EQ(jitter_code, 2) << jitter;
}

TEST(LinkEmulatorCli, WithoutRootItSaysSoAndExits1) {
  // As root, the same program as nobody (util-linux's setpriv).
  const std::string prefix = ::geteuid() == 0 ? "setpriv --reuid=65534 --regid=65534 --clear-groups " : "";
  const CommandResult r = RunCommand(prefix + LinkEmulatorBinary() + " --profile wifi 2>&1");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("needs root"), std::string::npos) << r.output;
}

class EmulatedLinkTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const std::string why = NetnsHosts::Unavailable(); !why.empty()) GTEST_SKIP() << why;
    if (const std::string why = EmulatedLink::Unavailable(); !why.empty()) {
      // Root and namespaces, yet no emulator: on CI (scripts/setup.sh's machine) a failure.
      if (std::getenv("CI") != nullptr) FAIL() << why;
      GTEST_SKIP() << why;
    }
    hosts_ = std::make_unique<NetnsHosts>(2);
    ASSERT_TRUE(hosts_->ok()) << hosts_->error();
  }

  EmulatedLinks Emulate(const std::string& profile, std::vector<std::string> extra = {}) {
    std::string error;
    EmulatedLinkOptions options = LinkOptions(profile, std::move(extra));
    options.seed = 7;
    EmulatedLinks links = EmulateEveryHost(*hosts_, options, &error);
    EXPECT_EQ(links.size(), 2u) << error;
    return links;
  }
  // link_probe in host k.
  std::unique_ptr<Process> Probe(int k, std::vector<std::string> args) {
    args.insert(args.begin(), ROVER_LINK_PROBE_BIN);
    ProcessOptions options;
    options.netns_exec = hosts_->ExecIn(k);
    auto p = Process::Start(args, options);
    EXPECT_TRUE(p);
    return p;
  }
  // A listening probe (echo or sink) in host k, once its socket is bound.
  std::unique_ptr<Process> Listener(int k, const std::string& mode) {
    auto p = Probe(k, {mode, "--port", std::to_string(kPort), "--duration", "30"});
    if (p) {
      EXPECT_TRUE(WaitForLogMatch(*p, "listening", 5s)) << p->LogTail();
    }
    return p;
  }
  std::unique_ptr<Process> Ping(int k, const std::string& to, int count, double interval_ms, int size = 64) {
    return Probe(k, {"ping", "--to", to, "--port", std::to_string(kPort), "--count", std::to_string(count),
                     "--interval-ms", std::to_string(interval_ms), "--size", std::to_string(size)});
  }
  // A probe's JSON line, after it ends by itself (`wait`) or is stopped.
  static json Output(Process& p, std::chrono::milliseconds wait = 0ms) {
    if (wait > 0ms) {
      EXPECT_TRUE(p.Wait(wait)) << p.LogTail();
    }
    EXPECT_EQ(p.Stop(), 0) << p.LogTail();
    const std::string log = ReadFile(p.log_path());
    const std::size_t at = log.rfind("\n{");
    const std::string line = log.substr(at == std::string::npos ? 0 : at + 1);
    return json::parse(line, nullptr, false);
  }
  // Ping host 1's echo from host 0: the JSON of the run.
  json RoundTrips(int count, double interval_ms) {
    auto echo = Listener(1, "echo");
    auto ping = Ping(0, hosts_->Address(1), count, interval_ms);
    if (!echo || !ping) return {};
    const auto ms = std::chrono::milliseconds(static_cast<int>(count * interval_ms) + 10000);
    json out = Output(*ping, ms);
    out["echo"] = Output(*echo);
    return out;
  }

  std::unique_ptr<NetnsHosts> hosts_;
};

TEST_F(EmulatedLinkTest, RadioRoundTripIsTwiceTheOneWayDelayInOrder) {
  auto links = Emulate("radio");
  ASSERT_EQ(links.size(), 2u);
  // 70 ms apart, more than the jitter's 60 ms span: no packet waits for the one before.
  const json out = RoundTrips(80, 70.0);
  ASSERT_FALSE(out.is_discarded());
  const std::vector<double> rtt = RoundTripsMs(out);
  ASSERT_GT(rtt.size(), 60u) << "80 pings, 90 % expected back";
  const double median = Quantile(rtt, 0.5), p99 = Quantile(rtt, 0.99);
  std::printf("radio round trip: median %.1f ms, p99 %.1f ms, min %.1f, max %.1f (%zu replies)\n", median,
              p99, Quantile(rtt, 0.0), Quantile(rtt, 1.0), rtt.size());
  RecordProperty("radio_rtt_median_ms", std::to_string(median));
  RecordProperty("radio_rtt_p99_ms", std::to_string(p99));
  EXPECT_NEAR(median, 300.0, 0.15 * 300.0);
  // Each way within 150 ± 30 ms: the sum within [240, 360], plus the machine's own delay.
  EXPECT_GE(Quantile(rtt, 0.0), 240.0);
  EXPECT_LE(Quantile(rtt, 1.0), 360.0 + 30.0);
  EXPECT_EQ(out.at("reordered").get<int>(), 0);
}

TEST_F(EmulatedLinkTest, RadioLosesNearFivePercentEachWayAndKeepsTheOrder) {
  auto links = Emulate("radio");
  ASSERT_EQ(links.size(), 2u);
  // 400 small packets a second each way (340 kbit/s of frames, under the rate), 2.5 ms
  // apart: far inside the jitter's span, so the order is kept by the emulator alone.
  const json out = RoundTrips(2000, 2.5);
  ASSERT_FALSE(out.is_discarded());
  const double at_echo = out.at("echo").at("received").get<double>();
  const double back = out.at("received").get<double>();
  const double there_loss = 1.0 - at_echo / 2000.0;
  const double back_loss = 1.0 - back / at_echo;
  std::printf("radio loss: %.2f %% there, %.2f %% back\n", 100 * there_loss, 100 * back_loss);
  RecordProperty("radio_loss_there", std::to_string(there_loss));
  RecordProperty("radio_loss_back", std::to_string(back_loss));
  // Binomial(2000, 0.05): standard deviation 0.49 %; 3..7 % is four of them.
  EXPECT_GT(there_loss, 0.03);
  EXPECT_LT(there_loss, 0.07);
  EXPECT_GT(back_loss, 0.03);
  EXPECT_LT(back_loss, 0.07);
  EXPECT_EQ(out.at("reordered").get<int>(), 0);
  for (auto& link : links) {
    const LinkCounts c = link->Stop();
    ASSERT_TRUE(c.parsed) << link->LogTail();
    EXPECT_EQ(c.exit_code, 0);
    EXPECT_GE(c.passed + c.lost, 1900u);
    EXPECT_EQ(c.overflows, 0u);
    std::printf(
        "host %d: passed %llu, lost %llu, mean delay %.2f ms, released late by %.3f ms on average, %.3f at "
        "most\n",
        link->host(), static_cast<unsigned long long>(c.passed), static_cast<unsigned long long>(c.lost),
        c.mean_delay_ms, c.mean_late_ms, c.max_late_ms);
    // 2.5 ms apart, a packet often waits for the one before (the order is kept): the mean
    // rises from 150 ms towards 180 ms, and never leaves 150 ± 30 ms.
    EXPECT_GT(c.mean_delay_ms, 150.0);
    EXPECT_LT(c.mean_delay_ms, 180.0);
  }
}

TEST_F(EmulatedLinkTest, ASaturatingStreamGetsTheRadiosRate) {
  auto links = Emulate("radio");
  ASSERT_EQ(links.size(), 2u);
  auto sink = Listener(1, "sink");
  auto echo = Probe(1, {"echo", "--port", std::to_string(kPort + 1), "--duration", "30"});
  ASSERT_TRUE(sink && echo);
  ASSERT_TRUE(WaitForLogMatch(*echo, "listening", 5s));
  // 1000 kbit/s offered, twice the rate, for 4 s; a ping beside it sees the queue.
  auto blast = Probe(0, {"blast", "--to", hosts_->Address(1), "--port", std::to_string(kPort), "--rate-kbit",
                         "1000", "--size", "1000", "--duration", "4"});
  auto ping = Probe(0, {"ping", "--to", hosts_->Address(1), "--port", std::to_string(kPort + 1), "--count",
                        "30", "--interval-ms", "100"});
  ASSERT_TRUE(blast && ping);
  (void)Output(*blast, 10s);
  const json pinged = Output(*ping, 10s);
  std::this_thread::sleep_for(500ms);  // what is still queued
  const json got = Output(*sink);
  ASSERT_FALSE(got.is_discarded());
  const double seconds =
      static_cast<double>(got.at("last_ns").get<std::int64_t>() - got.at("first_ns").get<std::int64_t>()) /
      1e9;
  ASSERT_GT(seconds, 3.0);
  const double kbit = got.at("frame_bytes").get<double>() * 8.0 / seconds / 1000.0;
  const double loaded = Quantile(RoundTripsMs(pinged), 0.5);
  std::printf("radio throughput: %.1f kbit/s of frames over %.2f s; round trip under it %.1f ms\n", kbit,
              seconds, loaded);
  RecordProperty("radio_throughput_kbit", std::to_string(kbit));
  RecordProperty("radio_loaded_rtt_median_ms", std::to_string(loaded));
  EXPECT_NEAR(kbit, 500.0, 0.15 * 500.0);
  EXPECT_EQ(got.at("reordered").get<int>(), 0);
  // The full queue (150 ms of the rate) adds up to 150 ms one way.
  EXPECT_GT(loaded, 300.0 + 75.0);
  EXPECT_LT(loaded, 300.0 + 150.0 + 60.0);
}

TEST_F(EmulatedLinkTest, ACutBySignalDropsEverythingUntilRestored) {
  auto links = Emulate("radio", {"--loss", "0"});
  ASSERT_EQ(links.size(), 2u);
  auto echo = Listener(1, "echo");
  auto ping = Ping(0, hosts_->Address(1), 250, 20.0);  // 5 s
  ASSERT_TRUE(echo && ping);
  std::this_thread::sleep_for(1500ms);
  ASSERT_TRUE(CutAll(links, true)) << links[0]->LogTail() << links[1]->LogTail();
  const std::int64_t cut_ns = NowNs();
  EXPECT_TRUE(links[0]->IsCut() && links[1]->IsCut());
  std::this_thread::sleep_for(1500ms);
  const std::int64_t restore_ns = NowNs();
  ASSERT_TRUE(CutAll(links, false));
  const std::int64_t restored_ns = NowNs();
  const json out = Output(*ping, 15s);
  ASSERT_FALSE(out.is_discarded());
  int during = 0, after_sent = 0, after_back = 0, before_back = 0;
  for (std::size_t i = 0; i < out.at("send_ns").size(); ++i) {
    const auto sent = out["send_ns"][i].get<std::int64_t>(), got = out["recv_ns"][i].get<std::int64_t>();
    if (got > cut_ns && got < restore_ns) ++during;
    if (sent < cut_ns - 400'000'000 && got != 0) ++before_back;
    if (sent > restored_ns) {
      ++after_sent;
      after_back += got != 0 ? 1 : 0;
    }
  }
  std::printf("cut: %d replies during the cut; %d of %d pings sent after it back\n", during, after_back,
              after_sent);
  EXPECT_GT(before_back, 40) << "the link worked before";
  EXPECT_EQ(during, 0) << "nothing crosses a cut link, not even what was in flight";
  EXPECT_GT(after_sent, 50);
  EXPECT_EQ(after_back, after_sent) << "loss 0: everything comes back after the restore";
  for (auto& link : links) {
    const LinkCounts c = link->Stop();
    EXPECT_GT(c.cut, 0u) << link->LogTail();
    EXPECT_EQ(c.lost, 0u);
  }
}

TEST_F(EmulatedLinkTest, TheCutProfileCutsOnSchedule) {
  std::string error;
  // Host 0's egress only, lossless, cut 1 s after ready for 1 s; host 1 is not emulated.
  auto link = EmulatedLink::Start(
      *hosts_, 0, LinkOptions("cut", {"--loss", "0", "--cut-after", "1", "--cut-for", "1"}), &error);
  ASSERT_TRUE(link) << error;
  auto echo = Listener(1, "echo");
  auto ping = Ping(0, hosts_->Address(1), 150, 20.0);  // 3 s
  ASSERT_TRUE(echo && ping);
  const json out = Output(*ping, 15s);
  ASSERT_FALSE(out.is_discarded());
  const std::string log = ReadFile(link->process().log_path());
  EXPECT_NE(log.find("link: cut (scheduled)"), std::string::npos) << log;
  EXPECT_NE(log.find("link: restored (scheduled)"), std::string::npos) << log;
  // 1 s of 20 ms pings lost, and those in flight when it started (up to 180 ms of them).
  const int lost = 150 - out.at("received").get<int>();
  std::printf("scheduled cut: %d of 150 pings lost\n", lost);
  EXPECT_GE(lost, 45);
  EXPECT_LE(lost, 50 + 10 + 5);
  EXPECT_FALSE(link->IsCut());
}

TEST_F(EmulatedLinkTest, WifiRoundTripIsFortyMilliseconds) {
  auto links = Emulate("wifi");
  ASSERT_EQ(links.size(), 2u);
  const json out = RoundTrips(100, 20.0);
  ASSERT_FALSE(out.is_discarded());
  const std::vector<double> rtt = RoundTripsMs(out);
  ASSERT_GT(rtt.size(), 90u);
  const double median = Quantile(rtt, 0.5), p99 = Quantile(rtt, 0.99);
  std::printf("wifi round trip: median %.2f ms, p99 %.2f ms\n", median, p99);
  RecordProperty("wifi_rtt_median_ms", std::to_string(median));
  RecordProperty("wifi_rtt_p99_ms", std::to_string(p99));
  EXPECT_NEAR(median, 40.0, 0.15 * 40.0);
  EXPECT_EQ(out.at("reordered").get<int>(), 0);
}

TEST_F(EmulatedLinkTest, TheUserspaceDelayCostsLittle) {
  // The same pings without emulators, then through emulators that add nothing.
  const std::vector<double> bare = RoundTripsMs(RoundTrips(200, 5.0));
  auto links = Emulate("wifi", {"--delay-ms", "0", "--loss", "0", "--rate-kbit", "1000000"});
  ASSERT_EQ(links.size(), 2u);
  const std::vector<double> emulated = RoundTripsMs(RoundTrips(200, 5.0));
  ASSERT_EQ(bare.size(), 200u);
  ASSERT_EQ(emulated.size(), 200u);
  const double overhead_ms = (Quantile(emulated, 0.5) - Quantile(bare, 0.5)) / 2.0;
  const double overhead_p99_ms = (Quantile(emulated, 0.99) - Quantile(bare, 0.99)) / 2.0;
  std::printf(
      "userspace delay: round trip %.3f ms bare, %.3f ms through the queue: %.3f ms a packet (p99 %.3f)\n",
      Quantile(bare, 0.5), Quantile(emulated, 0.5), overhead_ms, overhead_p99_ms);
  RecordProperty("userspace_overhead_ms", std::to_string(overhead_ms));
  EXPECT_LT(overhead_ms, 2.0);
}

TEST_F(EmulatedLinkTest, StoppingOrFailingLeavesTheHostAsItWas) {
  const auto state = [this] {
    return hosts_->Run(0, "tc qdisc show dev eth0; iptables -S OUTPUT; ip6tables -S OUTPUT").second;
  };
  const std::string before = state();
  std::string error;
  auto link = EmulatedLink::Start(*hosts_, 0, LinkOptions("radio"), &error);
  ASSERT_TRUE(link) << error;
  const std::string during = state();
  EXPECT_NE(during.find("tbf"), std::string::npos) << during;
  EXPECT_NE(during.find("-o eth0 -j NFQUEUE --queue-num 0 --queue-bypass"), std::string::npos) << during;
  // A second one on the same interface (its own queue) fails and leaves the first's alone.
  auto second = EmulatedLink::Start(*hosts_, 0, LinkOptions("radio", {"--queue-num", "1"}), &error);
  EXPECT_FALSE(second);
  EXPECT_NE(error.find("has a root qdisc already"), std::string::npos) << error;
  EXPECT_EQ(state(), during);
  EXPECT_EQ(link->Stop().exit_code, 0) << link->LogTail();
  EXPECT_EQ(state(), before);
  // iptables missing (a PATH with tc only): the qdisc it had added is removed again.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("link-path-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::filesystem::create_symlink("/usr/sbin/tc", dir / "tc");
  ProcessOptions options;
  options.netns_exec = hosts_->ExecIn(0);
  auto failing = Process::Start(
      {"env", "PATH=" + dir.string() + ":/usr/bin:/bin", LinkEmulatorBinary(), "--profile", "radio"},
      options);
  ASSERT_TRUE(failing);
  EXPECT_EQ(failing->Wait(10s), 1);
  EXPECT_NE(ReadFile(failing->log_path()).find("NFQUEUE unavailable: iptables not found"), std::string::npos)
      << failing->LogTail();
  EXPECT_EQ(state(), before);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace rover::testing
