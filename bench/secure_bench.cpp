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

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "harness.hpp"
#include "process.hpp"
#include "rover/common/clock.hpp"
#include "rover/common/log.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover_msgsPubSubTypes.h"

namespace {

using namespace std::chrono_literals;
namespace msg = rover::msg;
namespace topics = rover::topics;
namespace fs = std::filesystem;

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
  rover::dds::SecurityOptions security;
  if (secured) security = {g_keystore, "bench"};
  return rover::bench::MakeParticipant("secure_bench", domain, "secure_bench", security);
}

using rover::bench::Percentiles;
using rover::bench::Summarise;

// The same method as stack_bench (rover::bench::MeasureCommandToWheel); the detector
// threshold is one ramp step (0.01 rad/s), the one the DDS Security figures in
// docs/BENCHMARKS.md are measured with.
Percentiles MeasureLatency(bool secured, double seconds) {
  const int domain = rover::testing::FreshDomainId();
  auto participant = BenchParticipant(domain, secured);
  rover::bench::WheelLatencyOptions options;
  options.tool = "secure_bench";
  options.vehicle_argv = Cat(
      {g_bin + "/rover-vehicle", "--domain", std::to_string(domain), "--plant", "dds", "--log-level", "warn"},
      Sec(secured, "vehicle"));
  options.seconds = seconds;
  options.moved_radps = 0.01;
  options.seed = 20261215;
  options.discovery_timeout = 30s;
  return rover::bench::MeasureCommandToWheel(*participant, options).latency_s;
}

double StartToFirstState(bool secured) {
  const int domain = rover::testing::FreshDomainId();
  auto participant = BenchParticipant(domain, secured);
  return rover::bench::StartToFirstState(
      *participant,
      Cat({g_bin + "/rover-vehicle", "--domain", std::to_string(domain), "--log-level", "warn"},
          Sec(secured, "vehicle")),
      30s);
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
      Cat({g_bin + "/rover-operator", "--domain", d, "--mission", (dir / "mission.txt").string(),
           "--output-dir", (dir / "snap").string(), "--snapshot-period", "1", "--wait-for-vehicle", "20"},
          Sec(secured, "operator")));
  // Discovery, handshakes and start-up are not "nominal".
  const std::vector<double> pct =
      rover::bench::MeasureCpuPercent("secure_bench", {vehicle.get(), op.get(), bridge.get()}, 4s, seconds);
  return Cpu{pct[0], pct[1], pct[2]};
}

int RunTool(const std::vector<std::string>& argv) {
  auto p = rover::testing::Process::Start(argv);
  const int code = p ? p->Wait(30s).value_or(-1) : -1;
  if (code != 0)
    std::fprintf(stderr, "secure_bench: %s failed:\n%s\n", argv[1].c_str(), p ? p->LogTail().c_str() : "");
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"roverlink: what DDS Security costs (secured vs unsecured, one run)", "secure_bench"};
  std::string bin_dir = "build/bin";
  double seconds = 15.0;
  int start_runs = 5;
  app.add_option("--bin-dir", bin_dir,
                 "where rover-vehicle, rover-operator, rover-bridge, rover-keystore are");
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
  if (RunTool({tool, "create-enclave", g_keystore, "bench", "--publish", "*", "--subscribe", "*"}) != 0)
    return 1;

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
              latency[1].n, latency[0].p50 * 1e6, latency[1].p50 * 1e6,
              ratio(latency[1].p50, latency[0].p50));
  std::printf("| command -> wheel setpoint p99 | %.0f us | %.0f us | %.2f |\n", latency[0].p99 * 1e6,
              latency[1].p99 * 1e6, ratio(latency[1].p99, latency[0].p99));
  std::printf("| command -> wheel setpoint max | %.0f us | %.0f us | %.2f |\n", latency[0].max * 1e6,
              latency[1].max * 1e6, ratio(latency[1].max, latency[0].max));
  std::printf("| start -> first rt/rover/state p50 (n = %zu / %zu) | %.0f ms | %.0f ms | %.2f |\n", s0.n,
              s1.n, s0.p50 * 1e3, s1.p50 * 1e3, ratio(s1.p50, s0.p50));
  std::printf("| start -> first rt/rover/state max | %.0f ms | %.0f ms | %.2f |\n", s0.max * 1e3,
              s1.max * 1e3, ratio(s1.max, s0.max));
  std::printf("| CPU rover-vehicle (simulator, 100 Hz) | %.1f %% | %.1f %% | %.2f |\n", cpu[0].vehicle,
              cpu[1].vehicle, ratio(cpu[1].vehicle, cpu[0].vehicle));
  std::printf("| CPU rover-operator (mission, dashboard) | %.1f %% | %.1f %% | %.2f |\n", cpu[0].op,
              cpu[1].op, ratio(cpu[1].op, cpu[0].op));
  std::printf("| CPU rover-bridge record (all topics) | %.1f %% | %.1f %% | %.2f |\n", cpu[0].bridge,
              cpu[1].bridge, ratio(cpu[1].bridge, cpu[0].bridge));
  std::printf("\nCPU over %.0f s each, 100 %% = one core.\n", seconds);
  return 0;
}
