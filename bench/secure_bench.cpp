// What DDS Security costs the running stack (docs/SECURITY.md), secured against
// unsecured, side by side in one run (each pair measured back to back):
//  1. command -> wheel setpoint latency through rover-vehicle with the DDS plant
//     (this process plays the drivers: 200 Hz sensor frames, reads rt/rover/wheel_cmd),
//     the same method as stack_bench;
//  2. process start -> first rt/rover/state received (secured: includes the PKI-DH
//     handshake and the key exchange);
//  3. CPU per process at nominal rates: vehicle (simulator), operator (mission),
//     bridge (recording everything).
// The keystore is made with rover-keystore in a temporary folder. Prints markdown,
// ratios secured / unsecured. Not a test: numbers, no pass/fail.
//
//   secure_bench --bin-dir build/bin [--seconds 15] [--start-runs 5]
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <random>
#include <sstream>
#include <thread>

#include "process.hpp"
#include "rover/common/clock.hpp"
#include "rover/common/log.hpp"
#include "rover/common/stats.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover_msgsPubSubTypes.h"

namespace {

using namespace std::chrono_literals;
using rover::NsToS;
namespace msg = rover::msg;
namespace topics = rover::topics;
namespace fs = std::filesystem;
const rover::SystemClock& Clock() { return rover::SystemClock::Instance(); }

std::string g_bin;       // build/bin
std::string g_keystore;  // the temporary keystore

/// Security flags for a process of `enclave`, or none in the unsecured run.
std::vector<std::string> Sec(bool secured, const std::string& enclave) {
  if (!secured) return {};
  return {"--security-keystore", g_keystore, "--security-enclave", enclave};
}
std::vector<std::string> Cat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

std::unique_ptr<rover::dds::Participant> BenchParticipant(int domain, bool secured) {
  rover::dds::ParticipantOptions o;
  o.domain_id = domain;
  o.name = "secure_bench";
  if (secured) o.security = {g_keystore, "bench"};
  std::string error;
  auto p = rover::dds::Participant::Create(o, &error);
  if (!p) {
    std::fprintf(stderr, "secure_bench: %s\n", error.c_str());
    std::exit(1);
  }
  return p;
}

struct Percentiles {
  double p50 = 0, p99 = 0, max = 0;
  std::size_t n = 0;
};
Percentiles Summarise(const std::vector<double>& v) {
  return {rover::Percentile(v, 50), rover::Percentile(v, 99), rover::Percentile(v, 100), v.size()};
}

Percentiles MeasureLatency(bool secured, double seconds) {
  const int domain = rover::testing::FreshDomainId();
  auto participant = BenchParticipant(domain, secured);
  std::string error;
  std::mutex m;
  double last_wheel = 0.0, value_at_toggle = 0.0, target = 0.2;
  std::vector<double> latencies;
  int64_t toggle_ns = 0;
  bool waiting = false;
  std::array<double, 6> echo{};
  auto wheel_reader = rover::dds::Reader<msg::WheelCommandPubSubType>::Create(
      *participant, topics::kWheelCmd,
      [&](const msg::WheelCommand& w, const rover::dds::SampleMeta&) {
        const int64_t now = Clock().MonotonicNs();
        std::lock_guard<std::mutex> lock(m);
        last_wheel = w.wheel_rate_radps()[0];
        echo = w.wheel_rate_radps();
        // First setpoint that moved toward the new target beyond one ramp step.
        const double toward = (target > 0.25 ? 1.0 : -1.0) * (last_wheel - value_at_toggle);
        if (waiting && toward > 0.01) {
          latencies.push_back(NsToS(now - toggle_ns));
          waiting = false;
        }
      },
      &error);
  auto sensors = rover::dds::Writer<msg::SensorFramePubSubType>::Create(*participant, topics::kSensors, &error);
  auto commands = rover::dds::Writer<msg::BodyTwistCommandPubSubType>::Create(*participant, topics::kRoverCmd, &error);
  if (!wheel_reader || !sensors || !commands) {
    std::fprintf(stderr, "secure_bench: %s\n", error.c_str());
    std::exit(1);
  }
  auto vehicle = rover::testing::Process::Start(Cat(
      {g_bin + "/rover-vehicle", "--domain", std::to_string(domain), "--plant", "dds", "--log-level", "warn"},
      Sec(secured, "vehicle")));
  std::atomic<bool> stop{false};
  std::thread drivers([&] {
    msg::SensorFrame f;
    f.vehicle_id("rover1");
    for (auto* imu : {&f.imu_body(), &f.imu_front(), &f.imu_rear()}) {
      imu->valid(true);
      imu->accel_mps2().z(9.8);
    }
    f.joint_encoders_valid(true);
    uint64_t seq = 0;
    int64_t next = Clock().MonotonicNs();
    while (!stop.load()) {
      f.seq(++seq);
      f.stamp_ns(Clock().WallNs());
      {
        std::lock_guard<std::mutex> lock(m);
        f.wheel_rate_radps(echo);
      }
      sensors->Write(f);
      next += rover::SToNs(1.0 / 200.0);
      rover::SleepUntilMonotonicNs(next);
    }
  });
  commands->WaitForReaders(1, 30s);
  msg::BodyTwistCommand c;
  c.vehicle_id("rover1");
  c.operator_id("secure_bench");
  c.enable(true);
  uint64_t seq = static_cast<uint64_t>(Clock().WallNs() / 1000);
  const int64_t start = Clock().MonotonicNs();
  int64_t next = start;
  int64_t next_toggle = start + rover::SToNs(2.0);
  std::mt19937 rng(20261215);
  std::uniform_real_distribution<double> phase(0.0, 0.01);
  while (NsToS(Clock().MonotonicNs() - start) < seconds) {
    if (Clock().MonotonicNs() >= next_toggle) {
      std::lock_guard<std::mutex> lock(m);
      target = target == 0.2 ? 0.3 : 0.2;
      value_at_toggle = last_wheel;
      toggle_ns = Clock().MonotonicNs();
      waiting = true;
      next_toggle += rover::SToNs(0.5 + phase(rng));  // seeded jitter: not phase-locked to the loop
    }
    c.seq(++seq);
    c.stamp_ns(Clock().WallNs());
    c.twist().linear_mps().x(target);
    commands->Write(c);
    next += rover::SToNs(1.0 / 50.0);
    rover::SleepUntilMonotonicNs(std::min(next, next_toggle));
  }
  stop.store(true);
  drivers.join();
  std::lock_guard<std::mutex> lock(m);
  return Summarise(latencies);
}

double StartToFirstState(bool secured) {
  const int domain = rover::testing::FreshDomainId();
  auto participant = BenchParticipant(domain, secured);
  std::string error;
  std::atomic<int64_t> first_ns{0};
  auto reader = rover::dds::Reader<msg::VehicleStatePubSubType>::Create(
      *participant, topics::kState,
      [&](const msg::VehicleState&, const rover::dds::SampleMeta&) {
        int64_t expected = 0;
        first_ns.compare_exchange_strong(expected, Clock().MonotonicNs());
      },
      &error);
  const int64_t t0 = Clock().MonotonicNs();
  auto vehicle = rover::testing::Process::Start(
      Cat({g_bin + "/rover-vehicle", "--domain", std::to_string(domain), "--log-level", "warn"},
          Sec(secured, "vehicle")));
  rover::testing::WaitUntil([&] { return first_ns.load() != 0; }, 30s, 1ms);
  return first_ns.load() == 0 ? -1.0 : NsToS(first_ns.load() - t0);
}

double CpuSeconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  std::getline(in, line);
  const auto close = line.rfind(')');
  if (close == std::string::npos) return 0.0;
  std::istringstream ss(line.substr(close + 2));
  std::string field;
  double utime = 0, stime = 0;
  for (int i = 3; i <= 15 && ss >> field; ++i) {
    if (i == 14) utime = std::stod(field);
    if (i == 15) stime = std::stod(field);
  }
  return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

struct Cpu {
  double vehicle = 0, op = 0, bridge = 0;  // [% of one core]
};

Cpu MeasureCpu(bool secured, double seconds, const fs::path& dir) {
  const std::string d = std::to_string(rover::testing::FreshDomainId());
  std::ofstream(dir / "mission.txt") << "1.0 hold\n" << seconds + 5 << " vx=0.3 wz=0.05\n";
  auto vehicle = rover::testing::Process::Start(
      Cat({g_bin + "/rover-vehicle", "--domain", d, "--log-level", "warn"}, Sec(secured, "vehicle")));
  auto bridge = rover::testing::Process::Start(
      Cat({g_bin + "/rover-bridge", "record", "--domain", d, "-o", (dir / "bench.mcap").string()},
          Sec(secured, "recorder")));
  auto op = rover::testing::Process::Start(
      Cat({g_bin + "/rover-operator", "--domain", d, "--mission", (dir / "mission.txt").string(), "--output-dir",
           (dir / "snap").string(), "--snapshot-period", "1", "--wait-for-vehicle", "20"},
          Sec(secured, "operator")));
  std::this_thread::sleep_for(4s);  // discovery, handshakes and start-up are not "nominal"
  const double v0 = CpuSeconds(vehicle->pid()), o0 = CpuSeconds(op->pid()), b0 = CpuSeconds(bridge->pid());
  const int64_t t0 = Clock().MonotonicNs();
  std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int>(seconds * 1000)));
  const double wall = NsToS(Clock().MonotonicNs() - t0);
  for (auto* p : {vehicle.get(), bridge.get(), op.get()}) {
    if (p == nullptr || !p->Running()) {
      std::fprintf(stderr, "secure_bench: a process of the CPU run is not running%s%s\n",
                   p != nullptr ? "; its log:\n" : "", p != nullptr ? p->LogTail().c_str() : "");
      std::exit(1);
    }
  }
  Cpu c;
  c.vehicle = 100.0 * (CpuSeconds(vehicle->pid()) - v0) / wall;
  c.op = 100.0 * (CpuSeconds(op->pid()) - o0) / wall;
  c.bridge = 100.0 * (CpuSeconds(bridge->pid()) - b0) / wall;
  return c;
}

int RunTool(const std::vector<std::string>& argv) {
  auto p = rover::testing::Process::Start(argv);
  const int code = p ? p->Wait(30s).value_or(-1) : -1;
  if (code != 0) std::fprintf(stderr, "secure_bench: %s failed:\n%s\n", argv[1].c_str(), p ? p->LogTail().c_str() : "");
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"roverlink: what DDS Security costs (secured vs unsecured, one run)", "secure_bench"};
  std::string bin_dir = "build/bin";
  double seconds = 15.0;
  int start_runs = 5;
  app.add_option("--bin-dir", bin_dir, "where rover-vehicle, rover-operator, rover-bridge, rover-keystore are");
  app.add_option("--seconds", seconds, "length of each latency and CPU run [s]")->check(CLI::PositiveNumber);
  app.add_option("--start-runs", start_runs, "start-up measurements per mode")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  rover::log::Init("secure_bench", rover::log::Level::kWarn);
  g_bin = bin_dir;
  for (const char* exe : {"rover-vehicle", "rover-operator", "rover-bridge", "rover-keystore"}) {
    if (access((bin_dir + "/" + exe).c_str(), X_OK) != 0) {
      std::fprintf(stderr, "secure_bench: %s/%s is not an executable; build first or pass --bin-dir\n",
                   bin_dir.c_str(), exe);
      return 1;
    }
  }
  const fs::path dir = fs::temp_directory_path() / ("secure_bench_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  g_keystore = (dir / "keystore").string();
  const std::string tool = bin_dir + "/rover-keystore";
  if (RunTool({tool, "init", g_keystore}) != 0) return 1;
  for (const char* e : {"vehicle", "operator", "recorder"}) {
    if (RunTool({tool, "create-enclave", g_keystore, e}) != 0) return 1;
  }
  // This process plays the drivers and the operator: it may publish and read anything.
  if (RunTool({tool, "create-enclave", g_keystore, "bench", "--publish", "*", "--subscribe", "*"}) != 0) return 1;

  Percentiles latency[2];
  std::vector<double> starts[2];
  Cpu cpu[2];
  for (int mode = 0; mode < 2; ++mode) {
    std::fprintf(stderr, "secure_bench: latency, %s ...\n", mode ? "secured" : "unsecured");
    latency[mode] = MeasureLatency(mode == 1, seconds);
  }
  for (int i = 0; i < start_runs; ++i) {
    for (int mode = 0; mode < 2; ++mode) {  // interleaved: the machine's load drifts
      const double t = StartToFirstState(mode == 1);
      if (t > 0) starts[mode].push_back(t);
    }
  }
  for (int mode = 0; mode < 2; ++mode) {
    std::fprintf(stderr, "secure_bench: CPU, %s ...\n", mode ? "secured" : "unsecured");
    cpu[mode] = MeasureCpu(mode == 1, seconds, dir);
  }
  fs::remove_all(dir);

  const Percentiles s0 = Summarise(starts[0]), s1 = Summarise(starts[1]);
  const auto ratio = [](double a, double b) { return b > 0 ? a / b : 0.0; };
  std::printf("| measurement | unsecured | secured | ratio secured / unsecured |\n|---|---:|---:|---:|\n");
  std::printf("| command -> wheel setpoint p50 (n = %zu / %zu) | %.0f us | %.0f us | %.2f |\n", latency[0].n,
              latency[1].n, latency[0].p50 * 1e6, latency[1].p50 * 1e6, ratio(latency[1].p50, latency[0].p50));
  std::printf("| command -> wheel setpoint p99 | %.0f us | %.0f us | %.2f |\n", latency[0].p99 * 1e6,
              latency[1].p99 * 1e6, ratio(latency[1].p99, latency[0].p99));
  std::printf("| command -> wheel setpoint max | %.0f us | %.0f us | %.2f |\n", latency[0].max * 1e6,
              latency[1].max * 1e6, ratio(latency[1].max, latency[0].max));
  std::printf("| start -> first rt/rover/state p50 (n = %zu / %zu) | %.0f ms | %.0f ms | %.2f |\n", s0.n, s1.n,
              s0.p50 * 1e3, s1.p50 * 1e3, ratio(s1.p50, s0.p50));
  std::printf("| start -> first rt/rover/state max | %.0f ms | %.0f ms | %.2f |\n", s0.max * 1e3, s1.max * 1e3,
              ratio(s1.max, s0.max));
  std::printf("| CPU rover-vehicle (simulator, 100 Hz) | %.1f %% | %.1f %% | %.2f |\n", cpu[0].vehicle, cpu[1].vehicle,
              ratio(cpu[1].vehicle, cpu[0].vehicle));
  std::printf("| CPU rover-operator (mission, dashboard) | %.1f %% | %.1f %% | %.2f |\n", cpu[0].op, cpu[1].op,
              ratio(cpu[1].op, cpu[0].op));
  std::printf("| CPU rover-bridge record (all topics) | %.1f %% | %.1f %% | %.2f |\n", cpu[0].bridge, cpu[1].bridge,
              ratio(cpu[1].bridge, cpu[0].bridge));
  std::printf("\nCPU over %.0f s each, 100 %% = one core.\n", seconds);
  return 0;
}
