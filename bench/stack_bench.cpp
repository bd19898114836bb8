// End-to-end measurements of the running stack (issue 8 / issue 5 benchmarks),
// side by side in one run:
//  1. command -> wheel setpoint latency through rover-vehicle (DDS plant: this
//     process plays the drivers, publishing sensor frames and reading
//     rt/rover/wheel_cmd), against a raw Fast DDS ping-pong of the same payload
//     (BodyTwistCommand) over the same transport (localhost profile);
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
  rover::dds::ParticipantOptions o;
  o.domain_id = domain;
  o.name = name;
  std::string error;
  auto p = rover::dds::Participant::Create(o, &error);
  if (!p) {
    std::fprintf(stderr, "stack_bench: %s\n", error.c_str());
    std::exit(1);
  }
  return p;
}

int RunPong(int domain) {
  auto participant = MakeParticipant(domain, "stack_bench_pong");
  std::string error;
  auto writer = rover::dds::Writer<msg::BodyTwistCommandPubSubType>::Create(*participant, kPong, &error);
  auto reader = rover::dds::Reader<msg::BodyTwistCommandPubSubType>::Create(
      *participant, kPing,
      [&](const msg::BodyTwistCommand& c, const rover::dds::SampleMeta&) { writer->Write(c); }, &error);
  if (!writer || !reader) return 1;
  while (getppid() != 1) std::this_thread::sleep_for(100ms);  // until the parent goes
  return 0;
}

struct Percentiles {
  double p50_us = 0, p99_us = 0, max_us = 0;
  std::size_t n = 0;
};
Percentiles Summarise(const std::vector<double>& seconds) {
  Percentiles p;
  p.n = seconds.size();
  p.p50_us = rover::Percentile(seconds, 50) * 1e6;
  p.p99_us = rover::Percentile(seconds, 99) * 1e6;
  p.max_us = rover::Percentile(seconds, 100) * 1e6;
  return p;
}

Percentiles MeasurePingPong(const std::string& self, int samples) {
  const int domain = rover::testing::FreshDomainId();
  auto participant = MakeParticipant(domain, "stack_bench_ping");
  std::string error;
  std::mutex m;
  std::vector<double> rtt_half;
  std::atomic<int64_t> sent_ns{0};
  std::atomic<uint64_t> waiting_seq{0};
  auto writer = rover::dds::Writer<msg::BodyTwistCommandPubSubType>::Create(*participant, kPing, &error);
  auto reader = rover::dds::Reader<msg::BodyTwistCommandPubSubType>::Create(
      *participant, kPong,
      [&](const msg::BodyTwistCommand& c, const rover::dds::SampleMeta&) {
        if (c.seq() != waiting_seq.load()) return;
        const double half = NsToS(Clock().MonotonicNs() - sent_ns.load()) / 2.0;
        std::lock_guard<std::mutex> lock(m);
        rtt_half.push_back(half);
      },
      &error);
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

// The newest rt/rover/diagnostics seen on a participant: the vehicle's own loop timing.
class LatestDiagnostics {
 public:
  explicit LatestDiagnostics(rover::dds::Participant& participant) {
    std::string error;
    reader_ = rover::dds::Reader<msg::DiagnosticsPubSubType>::Create(
        participant, topics::kDiagnostics,
        [this](const msg::Diagnostics& d, const rover::dds::SampleMeta&) {
          std::lock_guard<std::mutex> lock(m_);
          latest_ = d;
        },
        &error);
  }
  [[nodiscard]] std::optional<msg::Diagnostics> Get() const {
    std::lock_guard<std::mutex> lock(m_);
    return latest_;
  }

 private:
  mutable std::mutex m_;
  std::optional<msg::Diagnostics> latest_;
  std::unique_ptr<rover::dds::Reader<msg::DiagnosticsPubSubType>> reader_;  // last: goes first
};

// The vehicle with the DDS plant; this process is its drivers.
// Also returns the vehicle's last rt/rover/diagnostics of the run (*diag_out): its
// loop timing with the DDS plant, i.e. without the simulator's substeps in the thread.
// event_driven: the vehicle's default (a command reaches the drivers from the DDS
// callback); false runs it with --no-event-driven (the setpoint waits for the next cycle).
// *noise_out: the largest change between two successive setpoints at a steady command
// (the detector's floor; it must stay well under kMovedRadps).
constexpr double kMovedRadps = 1e-4;
Percentiles MeasureStackLatency(const std::string& bin_dir, double seconds, bool event_driven,
                                std::optional<msg::Diagnostics>* diag_out, double* noise_out) {
  const int domain = rover::testing::FreshDomainId();
  auto participant = MakeParticipant(domain, "stack_bench_drivers");
  std::string error;
  std::mutex m;
  LatestDiagnostics diagnostics(*participant);
  double last_wheel = 0.0;
  std::vector<double> latencies;
  int64_t toggle_ns = 0;
  double value_at_toggle = 0.0, target = 0.2;
  bool waiting = false;
  std::array<double, 6> echo{};
  double noise = 0.0;
  bool last_enable = false;

  auto wheel_reader = rover::dds::Reader<msg::WheelCommandPubSubType>::Create(
      *participant, topics::kWheelCmd,
      [&](const msg::WheelCommand& w, const rover::dds::SampleMeta&) {
        const int64_t now = Clock().MonotonicNs();
        std::lock_guard<std::mutex> lock(m);
        // Steady command, ramp long done (it takes 0.15 s): the setpoints' own jitter.
        // Disabled setpoints (the vehicle stopped: its sensor frames went stale on a loaded
        // machine) are not jitter.
        if (!waiting && toggle_ns != 0 && NsToS(now - toggle_ns) > 0.3 && w.enable() &&
            last_enable) {
          noise = std::max(noise, std::abs(w.wheel_rate_radps()[0] - last_wheel));
        }
        last_enable = w.enable();
        last_wheel = w.wheel_rate_radps()[0];
        echo = w.wheel_rate_radps();
        // The first setpoint that moved toward the new target. The rate limit allows
        // 3.3 rad/s^2 on this wheel, so a command applied dt after the previous
        // application moves it by 3.3 dt: the threshold must be far below one loop
        // period's step (0.033 rad/s) or the event path's first setpoint is missed,
        // and above the setpoints' jitter at a steady command (reported).
        const double toward = (target > 0.25 ? 1.0 : -1.0) * (last_wheel - value_at_toggle);
        if (waiting && toward > kMovedRadps) {
          latencies.push_back(NsToS(now - toggle_ns));
          waiting = false;
        }
      },
      &error);
  auto sensors = rover::dds::Writer<msg::SensorFramePubSubType>::Create(*participant, topics::kSensors, &error);
  auto commands = rover::dds::Writer<msg::BodyTwistCommandPubSubType>::Create(*participant, topics::kRoverCmd, &error);
  std::vector<std::string> args{"--domain", std::to_string(domain), "--plant", "dds",
                                "--log-level", "warn"};
  if (!event_driven) args.push_back("--no-event-driven");
  auto vehicle = rover::testing::Process::Start(VehicleArgv(bin_dir, args));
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
  commands->WaitForReaders(1, 20s);
  msg::BodyTwistCommand c;
  c.vehicle_id("rover1");
  c.operator_id("stack_bench");
  c.enable(true);
  uint64_t seq = static_cast<uint64_t>(Clock().WallNs() / 1000);
  const int64_t start = Clock().MonotonicNs();
  int64_t next = start;
  int64_t next_toggle = start + rover::SToNs(2.0);  // let it settle first
  std::mt19937 rng(20261213);
  std::uniform_real_distribution<double> phase(0.0, 0.01);
  while (NsToS(Clock().MonotonicNs() - start) < seconds) {
    const int64_t now = Clock().MonotonicNs();
    if (now >= next_toggle) {
      std::lock_guard<std::mutex> lock(m);
      target = target == 0.2 ? 0.3 : 0.2;
      value_at_toggle = last_wheel;
      toggle_ns = Clock().MonotonicNs();
      waiting = true;
      // 0.5 s plus a seeded random part: a fixed interval (50 loop periods) would
      // lock the toggles to one phase of the vehicle's loop and measure one latency.
      next_toggle += rover::SToNs(0.5 + phase(rng));
    }
    c.seq(++seq);
    c.stamp_ns(Clock().WallNs());
    c.twist().linear_mps().x(target);
    commands->Write(c);
    next += rover::SToNs(1.0 / 50.0);
    // A toggle is sent as soon as it is due, not at the next 50 Hz slot.
    rover::SleepUntilMonotonicNs(std::min(next, next_toggle));
  }
  stop.store(true);
  drivers.join();
  *diag_out = diagnostics.Get();
  std::lock_guard<std::mutex> lock(m);
  *noise_out = noise;
  return Summarise(latencies);
}

Percentiles MeasureStartToFirstState(const std::string& bin_dir, int runs) {
  std::vector<double> times;
  for (int i = 0; i < runs; ++i) {
    const int domain = rover::testing::FreshDomainId();
    auto participant = MakeParticipant(domain, "stack_bench_start");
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
        VehicleArgv(bin_dir, {"--domain", std::to_string(domain), "--log-level", "warn"}));
    rover::testing::WaitUntil([&] { return first_ns.load() != 0; }, 20s, 1ms);
    if (first_ns.load() != 0) times.push_back(NsToS(first_ns.load() - t0));
  }
  return Summarise(times);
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

struct CpuReport {
  double vehicle_pct = 0, operator_pct = 0, bridge_pct = 0;
  std::optional<msg::Diagnostics> diag;
};

CpuReport MeasureCpu(const std::string& bin_dir, double seconds) {
  const int domain = rover::testing::FreshDomainId();
  auto participant = MakeParticipant(domain, "stack_bench_cpu");
  CpuReport report;
  LatestDiagnostics diagnostics(*participant);
  const std::string dir = "/tmp/stack_bench_" + std::to_string(getpid());
  std::system(("mkdir -p " + dir).c_str());
  std::ofstream(dir + "/mission.txt") << "1.0 hold\n" << seconds + 5 << " vx=0.3 wz=0.05\n";
  const std::string d = std::to_string(domain);
  auto vehicle =
      rover::testing::Process::Start(VehicleArgv(bin_dir, {"--domain", d, "--log-level", "warn"}));
  auto bridge = rover::testing::Process::Start(
      {bin_dir + "/rover-bridge", "record", "--domain", d, "-o", dir + "/bench.mcap"});
  auto op = rover::testing::Process::Start({bin_dir + "/rover-operator", "--domain", d, "--mission",
                                            dir + "/mission.txt", "--output-dir", dir + "/snap",
                                            "--snapshot-period", "1"});
  std::this_thread::sleep_for(3s);  // discovery and start-up are not "nominal"
  const double v0 = CpuSeconds(vehicle->pid()), o0 = CpuSeconds(op->pid()),
               b0 = CpuSeconds(bridge->pid());
  const int64_t t0 = Clock().MonotonicNs();
  std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int>(seconds * 1000)));
  const double wall = NsToS(Clock().MonotonicNs() - t0);
  // A process that died (or never started) would read as "0 % CPU": fail instead.
  for (auto* p : {vehicle.get(), bridge.get(), op.get()}) {
    if (p == nullptr || !p->Running()) {
      std::fprintf(stderr, "stack_bench: a process of the CPU run is not running%s%s\n",
                   p != nullptr ? "; its log:\n" : "", p != nullptr ? p->LogTail().c_str() : "");
      std::exit(1);
    }
  }
  report.vehicle_pct = 100.0 * (CpuSeconds(vehicle->pid()) - v0) / wall;
  report.operator_pct = 100.0 * (CpuSeconds(op->pid()) - o0) / wall;
  report.bridge_pct = 100.0 * (CpuSeconds(bridge->pid()) - b0) / wall;
  report.diag = diagnostics.Get();
  std::system(("rm -rf " + dir).c_str());
  return report;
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

  for (const char* exe : {"rover-vehicle", "rover-operator", "rover-bridge"}) {
    const std::string path = bin_dir + "/" + exe;
    if (access(path.c_str(), X_OK) != 0) {
      std::fprintf(stderr, "stack_bench: %s is not an executable; build first (scripts/build.sh) or pass --bin-dir\n",
                   path.c_str());
      return 1;
    }
  }

  char self[4096] = {};
  const ssize_t n = readlink("/proc/self/exe", self, sizeof(self) - 1);
  const std::string self_path(self, n > 0 ? static_cast<std::size_t>(n) : 0);

  std::fprintf(stderr, "stack_bench: raw ping-pong ...\n");
  const Percentiles raw = MeasurePingPong(self_path, static_cast<int>(seconds * 100));
  std::fprintf(stderr, "stack_bench: command -> wheel setpoint through rover-vehicle ...\n");
  std::optional<msg::Diagnostics> dds_plant_diag, loop_bound_diag;
  double noise = 0.0, loop_noise = 0.0;
  const Percentiles stack = MeasureStackLatency(bin_dir, seconds, true, &dds_plant_diag, &noise);
  std::fprintf(stderr, "stack_bench: the same, loop-bound (--no-event-driven) ...\n");
  const Percentiles loop_bound =
      MeasureStackLatency(bin_dir, seconds, false, &loop_bound_diag, &loop_noise);
  std::fprintf(stderr, "stack_bench: start to first state ...\n");
  const Percentiles start = MeasureStartToFirstState(bin_dir, 5);
  std::fprintf(stderr, "stack_bench: CPU at nominal rates ...\n");
  const CpuReport cpu = MeasureCpu(bin_dir, seconds);

  std::printf("| measurement | n | p50 | p99 | max |\n|---|---:|---:|---:|---:|\n");
  std::printf("| raw Fast DDS ping-pong, one way (BodyTwistCommand, localhost profile) | %zu | %.0f us | %.0f us | %.0f us |\n",
              raw.n, raw.p50_us, raw.p99_us, raw.max_us);
  std::printf("| command -> wheel setpoint through rover-vehicle (event-driven, DDS plant) | %zu | %.0f us | %.0f us | %.0f us |\n",
              stack.n, stack.p50_us, stack.p99_us, stack.max_us);
  std::printf("| ratio event-driven / raw | | %.1f | %.1f | |\n", stack.p50_us / raw.p50_us,
              stack.p99_us / raw.p99_us);
  std::printf("| command -> wheel setpoint, loop-bound (--no-event-driven, 100 Hz loop, DDS plant) | %zu | %.0f us | %.0f us | %.0f us |\n",
              loop_bound.n, loop_bound.p50_us, loop_bound.p99_us, loop_bound.max_us);
  std::printf("| ratio loop-bound / raw | | %.1f | %.1f | |\n", loop_bound.p50_us / raw.p50_us,
              loop_bound.p99_us / raw.p99_us);
  std::printf("| process start -> first rt/rover/state received | %zu | %.0f ms | %.0f ms | %.0f ms |\n\n",
              start.n, start.p50_us / 1000, start.p99_us / 1000, start.max_us / 1000);
  std::printf("(detector: first setpoint moved > %.0e rad/s toward the new target; setpoint "
              "jitter at a steady command: %.1e rad/s event-driven, %.1e rad/s loop-bound)\n\n",
              kMovedRadps, noise, loop_noise);
  std::printf("CPU at nominal rates over %.0f s (100 %% = one core): rover-vehicle %.1f %%, "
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
    std::printf("%s:\n"
                "compute p50 %.1f us, p99 %.1f us, max %.1f us; period p50 %.3f ms, p99 %.3f ms "
                "(jitter p99 %.1f %% of the period), max %.3f ms; missed deadlines %llu of %llu cycles\n",
                what, d.compute_p50_s() * 1e6, d.compute_p99_s() * 1e6, d.compute_max_s() * 1e6,
                d.period_p50_s() * 1e3, d.period_p99_s() * 1e3,
                100.0 * std::abs(d.period_p99_s() - period) / period, d.period_max_s() * 1e3,
                static_cast<unsigned long long>(d.missed_deadlines()),
                static_cast<unsigned long long>(d.cycles()));
  };
  if (dds_plant_diag) {
    print_loop("rover-vehicle loop with the DDS plant (drivers emulated by this bench, 200 Hz frames; last 1000 cycles)",
               *dds_plant_diag);
  }
  if (cpu.diag) {
    print_loop("rover-vehicle loop on the simulator (last 1000 cycles, operator and bridge running)",
               *cpu.diag);
  }
  return 0;
}
