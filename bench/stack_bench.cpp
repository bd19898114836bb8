// End-to-end measurements of the running stack (docs/BENCHMARKS.md "Whole stack"),
// side by side in one run:
//  1. command -> wheel setpoint latency through rover-vehicle (DDS plant: this
//     process plays the drivers, publishing sensor frames and reading
//     rt/rover/wheel_cmd), against a raw Fast DDS ping-pong of the same payload
//     (BodyTwistCommand) over the same transport (localhost profile);
//     and the same over rover-sim as the drivers (this process beside it on the wire:
//     the setpoints it receives, and its frames to the first state that names them);
//  2. time from process start to the first rt/rover/state received;
//  3. CPU per process at nominal rates (vehicle on the simulator, operator
//     driving a mission, bridge recording), and the vehicle's own loop timing
//     from rt/rover/diagnostics.
// Prints a markdown report. Not a test: numbers, no pass/fail.
//
//   stack_bench --bin-dir build/bin [--seconds 20]
//   stack_bench pong --domain N        (the ping-pong echo peer; started by the above)
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <optional>
#include <random>
#include <sstream>
#include <thread>

#include "harness.hpp"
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
const rover::SystemClock& Clock() { return rover::SystemClock::Instance(); }
std::vector<std::string> g_vehicle_args;  // e.g. --rt-priority=40

std::vector<std::string> VehicleArgv(const std::string& bin_dir, std::vector<std::string> args) {
  std::vector<std::string> argv{bin_dir + "/rover-vehicle"};
  argv.insert(argv.end(), args.begin(), args.end());
  argv.insert(argv.end(), g_vehicle_args.begin(), g_vehicle_args.end());
  return argv;
}

constexpr rover::topics::TopicSpec kPing{"rt/bench/ping", "rover::msg::BodyTwistCommand",
                                         rover::topics::kRoverCmd.qos};
constexpr rover::topics::TopicSpec kPong{"rt/bench/pong", "rover::msg::BodyTwistCommand",
                                         rover::topics::kRoverCmd.qos};

std::unique_ptr<rover::dds::Participant> MakeParticipant(int domain, const std::string& name) {
  return rover::bench::MakeParticipant("stack_bench", domain, name);
}

int RunPong(int domain) {
  auto participant = MakeParticipant(domain, "stack_bench_pong");
  auto writer = rover::dds::Writer<msg::BodyTwistCommandPubSubType>::Create(*participant, kPong);
  if (!writer.ok()) return 1;
  auto reader = rover::dds::Reader<msg::BodyTwistCommandPubSubType>::Create(
      *participant, kPing,
      [&](const msg::BodyTwistCommand& c, const rover::dds::SampleMeta&) { (*writer)->Write(c); });
  if (!reader.ok()) return 1;
  while (getppid() != 1) std::this_thread::sleep_for(100ms);  // until the parent goes
  return 0;
}

using rover::bench::Percentiles;
using rover::bench::Summarise;

Percentiles MeasurePingPong(const std::string& self, int samples) {
  const int domain = rover::testing::FreshDomainId();
  auto participant = MakeParticipant(domain, "stack_bench_ping");
  std::mutex m;
  std::vector<double> rtt_half;
  std::atomic<int64_t> sent_ns{0};
  std::atomic<uint64_t> waiting_seq{0};
  auto writer = rover::dds::Writer<msg::BodyTwistCommandPubSubType>::Create(*participant, kPing).value();
  auto reader = rover::dds::Reader<msg::BodyTwistCommandPubSubType>::Create(
                    *participant, kPong,
                    [&](const msg::BodyTwistCommand& c, const rover::dds::SampleMeta&) {
                      if (c.seq() != waiting_seq.load()) return;
                      const double half = NsToS(Clock().MonotonicNs() - sent_ns.load()) / 2.0;
                      std::lock_guard<std::mutex> lock(m);
                      rtt_half.push_back(half);
                    })
                    .value();
  auto pong = rover::testing::Process::Start({self, "pong", "--domain", std::to_string(domain)});
  writer->WaitForReaders(1, 20s);
  reader->WaitForWriters(1, 20s);
  std::this_thread::sleep_for(500ms);
  msg::BodyTwistCommand c;
  c.vehicle_id("rover1");
  for (int i = 1; i <= samples; ++i) {
    c.seq(static_cast<uint64_t>(i));
    c.stamp_ns(Clock().WallNs());
    waiting_seq.store(static_cast<uint64_t>(i));
    sent_ns.store(Clock().MonotonicNs());
    writer->Write(c);
    std::this_thread::sleep_for(10ms);  // 100 Hz, like the control loop
  }
  std::lock_guard<std::mutex> lock(m);
  return Summarise(rtt_half);
}

// The vehicle with the DDS plant; this process is its drivers (rover::bench).
// event_driven: the vehicle's default (a command reaches the drivers from the DDS
// callback); false runs it with --no-event-driven (the setpoint waits for the next cycle).
constexpr double kMovedRadps = 1e-4;
rover::bench::WheelLatency MeasureStackLatency(const std::string& bin_dir, double seconds, bool event_driven,
                                               bool over_sim = false) {
  const int domain = rover::testing::FreshDomainId();
  auto participant = MakeParticipant(domain, "stack_bench_drivers");
  rover::bench::WheelLatencyOptions options;
  options.tool = "stack_bench";
  options.vehicle_argv =
      VehicleArgv(bin_dir, {"--domain", std::to_string(domain), "--plant", "dds", "--log-level", "warn"});
  if (!event_driven) options.vehicle_argv.push_back("--no-event-driven");
  if (over_sim) {
    options.sim_argv = {bin_dir + "/rover-sim", "--domain", std::to_string(domain), "--log-level", "warn"};
  }
  options.seconds = seconds;
  options.moved_radps = kMovedRadps;
  options.seed = 20261213;
  return rover::bench::MeasureCommandToWheel(*participant, options);
}

Percentiles MeasureStartToFirstState(const std::string& bin_dir, int runs) {
  std::vector<double> times;
  for (int i = 0; i < runs; ++i) {
    const int domain = rover::testing::FreshDomainId();
    auto participant = MakeParticipant(domain, "stack_bench_start");
    const double t = rover::bench::StartToFirstState(
        *participant, VehicleArgv(bin_dir, {"--domain", std::to_string(domain), "--log-level", "warn"}), 20s);
    if (t > 0) times.push_back(t);
  }
  return Summarise(times);
}

struct CpuReport {
  double vehicle_pct = 0, operator_pct = 0, bridge_pct = 0;
  std::optional<msg::Diagnostics> diag;
};

CpuReport MeasureCpu(const std::string& bin_dir, double seconds) {
  const int domain = rover::testing::FreshDomainId();
  auto participant = MakeParticipant(domain, "stack_bench_cpu");
  CpuReport report;
  rover::bench::LatestDiagnostics diagnostics(*participant);
  const std::string dir = "/tmp/stack_bench_" + std::to_string(getpid());
  std::system(("mkdir -p " + dir).c_str());
  std::ofstream(dir + "/mission.txt") << "1.0 hold\n" << seconds + 5 << " vx=0.3 wz=0.05\n";
  const std::string d = std::to_string(domain);
  auto vehicle = rover::testing::Process::Start(VehicleArgv(bin_dir, {"--domain", d, "--log-level", "warn"}));
  auto bridge = rover::testing::Process::Start(
      {bin_dir + "/rover-bridge", "record", "--domain", d, "-o", dir + "/bench.mcap"});
  auto op = rover::testing::Process::Start({bin_dir + "/rover-operator", "--domain", d, "--mission",
                                            dir + "/mission.txt", "--output-dir", dir + "/snap",
                                            "--snapshot-period", "1"});
  const std::vector<double> cpu =
      rover::bench::MeasureCpuPercent("stack_bench", {vehicle.get(), op.get(), bridge.get()}, 3s, seconds);
  report.vehicle_pct = cpu[0];
  report.operator_pct = cpu[1];
  report.bridge_pct = cpu[2];
  report.diag = diagnostics.Get();
  std::system(("rm -rf " + dir).c_str());
  return report;
}

// One markdown row per latency [us] and its ratio to the raw one-way of the same run.
struct LatencyRow {
  const char* what;
  const char* ratio_label;
  Percentiles us;
};
void PrintLatencyTable(const Percentiles& raw_us, const std::vector<LatencyRow>& rows) {
  const auto row = [](const char* what, const Percentiles& p) {
    std::printf("| %s | %zu | %.0f us | %.0f us | %.0f us |\n", what, p.n, p.p50, p.p99, p.max);
  };
  std::printf("| measurement | n | p50 | p99 | max |\n|---|---:|---:|---:|---:|\n");
  row("raw Fast DDS ping-pong, one way (BodyTwistCommand, localhost profile)", raw_us);
  for (const LatencyRow& r : rows) {
    row(r.what, r.us);
    std::printf("| ratio %s | | %.1f | %.1f | |\n", r.ratio_label, r.us.p50 / raw_us.p50,
                r.us.p99 / raw_us.p99);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"roverlink end-to-end benchmarks", "stack_bench"};
  std::string bin_dir = "build/bin";
  double seconds = 20.0;
  int domain = -1;
  app.add_option("--bin-dir", bin_dir, "where rover-vehicle, rover-operator, rover-bridge are");
  app.add_option("--seconds", seconds, "length of each timed run [s]");
  app.add_option("--vehicle-arg", g_vehicle_args, "extra argument for rover-vehicle (repeatable)");
  auto* pong = app.add_subcommand("pong", "echo peer for the raw ping-pong");
  pong->add_option("--domain", domain)->required();
  CLI11_PARSE(app, argc, argv);
  rover::log::Init("stack_bench", rover::log::Level::kWarn);
  if (*pong) return RunPong(domain);

  for (const char* exe : {"rover-vehicle", "rover-sim", "rover-operator", "rover-bridge"}) {
    const std::string path = bin_dir + "/" + exe;
    if (access(path.c_str(), X_OK) != 0) {
      std::fprintf(stderr,
                   "stack_bench: %s is not an executable; build first (scripts/build.sh) or pass --bin-dir\n",
                   path.c_str());
      return 1;
    }
  }

  char self[4096] = {};
  const ssize_t n = readlink("/proc/self/exe", self, sizeof(self) - 1);
  const std::string self_path(self, n > 0 ? static_cast<std::size_t>(n) : 0);

  std::fprintf(stderr, "stack_bench: raw ping-pong ...\n");
  const Percentiles raw_s = MeasurePingPong(self_path, static_cast<int>(seconds * 100));
  const Percentiles raw = Percentiles{raw_s.p50 * 1e6, raw_s.p99 * 1e6, raw_s.max * 1e6, raw_s.n};
  std::fprintf(stderr, "stack_bench: command -> wheel setpoint through rover-vehicle ...\n");
  const rover::bench::WheelLatency event_run = MeasureStackLatency(bin_dir, seconds, true);
  std::fprintf(stderr, "stack_bench: the same, loop-bound (--no-event-driven) ...\n");
  const rover::bench::WheelLatency loop_run = MeasureStackLatency(bin_dir, seconds, false);
  std::fprintf(stderr,
               "stack_bench: the same over rover-sim (the wire to it, its frames to the state) ...\n");
  const rover::bench::WheelLatency sim_run = MeasureStackLatency(bin_dir, seconds, true, true);
  // In microseconds for the report.
  const auto us = [](Percentiles p) { return Percentiles{p.p50 * 1e6, p.p99 * 1e6, p.max * 1e6, p.n}; };
  const Percentiles stack = us(event_run.latency_s), loop_bound = us(loop_run.latency_s);
  const std::optional<msg::Diagnostics>& dds_plant_diag = event_run.diagnostics;
  const double noise = event_run.noise_radps, loop_noise = loop_run.noise_radps;
  std::fprintf(stderr, "stack_bench: start to first state ...\n");
  const Percentiles start = us(MeasureStartToFirstState(bin_dir, 5));
  std::fprintf(stderr, "stack_bench: CPU at nominal rates ...\n");
  const CpuReport cpu = MeasureCpu(bin_dir, seconds);

  PrintLatencyTable(
      raw, {{"command -> wheel setpoint through rover-vehicle (event-driven, DDS plant)",
             "event-driven / raw", stack},
            {"command -> wheel setpoint, loop-bound (--no-event-driven, 100 Hz loop, DDS plant)",
             "loop-bound / raw", loop_bound},
            {"sensor frame -> first rt/rover/state that saw it (DDS plant, 50 Hz state slots)",
             "frame -> state / raw", us(event_run.frame_to_state_s)},
            {"command -> wheel setpoint on the wire to rover-sim (event-driven)", "rover-sim command / raw",
             us(sim_run.latency_s)},
            {"rover-sim's sensor frame (received here) -> first rt/rover/state that saw it",
             "rover-sim frame -> state / raw", us(sim_run.frame_to_state_s)}});
  std::printf("| process start -> first rt/rover/state received | %zu | %.0f ms | %.0f ms | %.0f ms |\n\n",
              start.n, start.p50 / 1000, start.p99 / 1000, start.max / 1000);
  std::printf(
      "(detector: first setpoint moved > %.0e rad/s toward the new target; setpoint "
      "jitter at a steady command: %.1e rad/s event-driven, %.1e rad/s loop-bound)\n\n",
      kMovedRadps, noise, loop_noise);
  std::printf(
      "CPU at nominal rates over %.0f s (100 %% = one core): rover-vehicle %.1f %%, "
      "rover-operator %.1f %%, rover-bridge record %.1f %%\n\n",
      seconds, cpu.vehicle_pct, cpu.operator_pct, cpu.bridge_pct);
  if (cpu.diag) {
    for (const auto& kv : cpu.diag->values()) {
      if (kv.key() == "plant_step_p99_us") {
        std::printf("(simulator plant substeps, excluded from compute: p99 %s us per cycle)\n",
                    kv.value().c_str());
      }
    }
  }
  const auto print_loop = [](const char* what, const msg::Diagnostics& d) {
    const double period = 1.0 / d.loop_rate_hz();
    std::printf(
        "%s:\n"
        "compute p50 %.1f us, p99 %.1f us, max %.1f us; period p50 %.3f ms, p99 %.3f ms "
        "(jitter p99 %.1f %% of the period), max %.3f ms; missed deadlines %llu of %llu cycles\n",
        what, d.compute_p50_s() * 1e6, d.compute_p99_s() * 1e6, d.compute_max_s() * 1e6,
        d.period_p50_s() * 1e3, d.period_p99_s() * 1e3, 100.0 * std::abs(d.period_p99_s() - period) / period,
        d.period_max_s() * 1e3, static_cast<unsigned long long>(d.missed_deadlines()),
        static_cast<unsigned long long>(d.cycles()));
  };
  if (dds_plant_diag) {
    print_loop(
        "rover-vehicle loop with the DDS plant (drivers emulated by this bench, 200 Hz frames; last 1000 "
        "cycles)",
        *dds_plant_diag);
  }
  if (cpu.diag) {
    print_loop("rover-vehicle loop on the simulator (last 1000 cycles, operator and bridge running)",
               *cpu.diag);
  }
  return 0;
}
