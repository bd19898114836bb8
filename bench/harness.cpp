#include "harness.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "fake_drivers.hpp"
#include "rover/common/clock.hpp"
#include "rover/common/stats.hpp"

namespace rover::bench {
namespace {
const SystemClock& Clock() { return SystemClock::Instance(); }
}  // namespace

std::unique_ptr<dds::Participant> MakeParticipant(const std::string& tool, int domain,
                                                  const std::string& name,
                                                  const dds::SecurityOptions& security) {
  dds::ParticipantOptions o;
  o.domain_id = domain;
  o.name = name;
  o.security = security;
  auto p = dds::Participant::Create(o);
  if (!p.ok()) {
    std::fprintf(stderr, "%s: %s\n", tool.c_str(), p.status().message().c_str());
    std::exit(1);
  }
  return std::move(p).value();
}

Percentiles Summarise(const std::vector<double>& samples) {
  return {Percentile(samples, 50), Percentile(samples, 99), Percentile(samples, 100), samples.size()};
}

double CpuSeconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  std::getline(in, line);
  const auto close = line.rfind(')');  // the command name may hold spaces and parentheses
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

std::vector<double> MeasureCpuPercent(const std::string& tool,
                                      const std::vector<testing::Process*>& processes,
                                      std::chrono::milliseconds warmup, double seconds) {
  std::this_thread::sleep_for(warmup);
  std::vector<double> start;
  for (testing::Process* p : processes) start.push_back(p != nullptr ? CpuSeconds(p->pid()) : 0.0);
  const int64_t t0 = Clock().MonotonicNs();
  std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int>(seconds * 1000)));
  const double wall = NsToS(Clock().MonotonicNs() - t0);
  std::vector<double> percent;
  for (std::size_t i = 0; i < processes.size(); ++i) {
    testing::Process* p = processes[i];
    if (p == nullptr || !p->Running()) {
      std::fprintf(stderr, "%s: a process of the CPU run is not running%s%s\n", tool.c_str(),
                   p != nullptr ? "; its log:\n" : "", p != nullptr ? p->LogTail().c_str() : "");
      std::exit(1);
    }
    percent.push_back(100.0 * (CpuSeconds(p->pid()) - start[i]) / wall);
  }
  return percent;
}

LatestDiagnostics::LatestDiagnostics(dds::Participant& participant) {
  auto reader = dds::Reader<msg::DiagnosticsPubSubType>::Create(
      participant, topics::kDiagnostics, [this](const msg::Diagnostics& d, const dds::SampleMeta&) {
        std::lock_guard<std::mutex> lock(m_);
        latest_ = d;
      });
  if (reader.ok()) reader_ = std::move(reader).value();
}

std::optional<msg::Diagnostics> LatestDiagnostics::Get() const {
  std::lock_guard<std::mutex> lock(m_);
  return latest_;
}

WheelLatency MeasureCommandToWheel(dds::Participant& participant, const WheelLatencyOptions& options) {
  std::mutex m;
  LatestDiagnostics diagnostics(participant);
  double last_wheel = 0.0;
  std::vector<double> latencies;
  int64_t toggle_ns = 0;
  double value_at_toggle = 0.0, target = 0.2;
  bool waiting = false;
  double noise = 0.0;
  bool last_enable = false;
  // Frame seq -> when it was written (a ring: a state names a frame of the last 50 ms).
  std::array<std::atomic<int64_t>, 1024> frame_sent_ns{};
  std::vector<double> frame_to_state;
  uint64_t last_state_frame = 0;
  auto states = dds::Reader<msg::VehicleStatePubSubType>::Create(
      participant, topics::kState, [&](const msg::VehicleState& s, const dds::SampleMeta&) {
        const int64_t now = Clock().MonotonicNs();
        const uint64_t k = s.sensor_seq();
        std::lock_guard<std::mutex> lock(m);
        if (k == 0 || k == last_state_frame) return;
        last_state_frame = k;
        const int64_t sent = frame_sent_ns[k % frame_sent_ns.size()].load();
        if (sent > 0 && toggle_ns != 0) frame_to_state.push_back(NsToS(now - sent));
      });
  const auto on_frame = [&](uint64_t seq, int64_t sent_ns) {
    frame_sent_ns[seq % frame_sent_ns.size()].store(sent_ns);
  };
  const auto on_setpoint = [&](const msg::WheelCommand& w, int64_t now) {
    std::lock_guard<std::mutex> lock(m);
    // Steady command, ramp long done (it takes 0.15 s): the setpoints' own jitter.
    // Disabled setpoints (the vehicle stopped: its sensor frames went stale on a loaded
    // machine) are not jitter.
    if (!waiting && toggle_ns != 0 && NsToS(now - toggle_ns) > 0.3 && w.enable() && last_enable) {
      noise = std::max(noise, std::abs(w.wheel_rate_radps()[0] - last_wheel));
    }
    last_enable = w.enable();
    last_wheel = w.wheel_rate_radps()[0];
    // The first setpoint that moved toward the new target. The rate limit allows
    // 3.3 rad/s^2 on this wheel, so a command applied dt after the previous
    // application moves it by 3.3 dt: the threshold must be far below one loop
    // period's step (0.033 rad/s) or the event path's first setpoint is missed,
    // and above the setpoints' jitter at a steady command (reported).
    const double toward = (target > 0.25 ? 1.0 : -1.0) * (last_wheel - value_at_toggle);
    if (waiting && toward > options.moved_radps) {
      latencies.push_back(NsToS(now - toggle_ns));
      waiting = false;
    }
  };
  // This process as the drivers, or beside rover-sim reading what crosses the wire.
  const bool over_sim = !options.sim_argv.empty();
  std::unique_ptr<testing::FakeDrivers> drivers;
  std::unique_ptr<dds::Reader<msg::WheelCommandPubSubType>> setpoints;
  std::unique_ptr<dds::Reader<msg::SensorFramePubSubType>> frames;
  std::string error;
  if (over_sim) {
    auto s = dds::Reader<msg::WheelCommandPubSubType>::Create(
        participant, topics::kWheelCmd,
        [&](const msg::WheelCommand& w, const dds::SampleMeta&) { on_setpoint(w, Clock().MonotonicNs()); });
    auto f = dds::Reader<msg::SensorFramePubSubType>::Create(
        participant, topics::kSensors, [&](const msg::SensorFrame& frame, const dds::SampleMeta&) {
          on_frame(frame.seq(), Clock().MonotonicNs());
        });
    if (s.ok() && f.ok()) {
      setpoints = std::move(s).value();
      frames = std::move(f).value();
    } else {
      error = s.ok() ? f.status().message() : s.status().message();
    }
  } else {
    drivers = std::make_unique<testing::FakeDrivers>(participant, on_setpoint, 200.0, on_frame);
    if (!drivers->ok()) error = drivers->error();
  }
  auto created = dds::Writer<msg::BodyTwistCommandPubSubType>::Create(participant, topics::kRoverCmd);
  if (!error.empty() || !created.ok() || !states.ok()) {
    std::fprintf(stderr, "%s: %s%s\n", options.tool.c_str(), error.c_str(),
                 created.status().message().c_str());
    std::exit(1);
  }
  const auto commands = std::move(created).value();
  std::unique_ptr<testing::Process> sim;
  if (over_sim) sim = testing::Process::Start(options.sim_argv);
  auto vehicle = testing::Process::Start(options.vehicle_argv);
  commands->WaitForReaders(1, options.discovery_timeout);
  msg::BodyTwistCommand c;
  c.vehicle_id("rover1");
  c.operator_id(options.tool);
  c.enable(true);
  uint64_t seq = static_cast<uint64_t>(Clock().WallNs() / 1000);
  const int64_t start = Clock().MonotonicNs();
  int64_t next = start;
  int64_t next_toggle = start + SToNs(2.0);  // let it settle first
  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<double> phase(0.0, 0.01);
  while (NsToS(Clock().MonotonicNs() - start) < options.seconds) {
    const int64_t now = Clock().MonotonicNs();
    if (now >= next_toggle) {
      std::lock_guard<std::mutex> lock(m);
      target = target == 0.2 ? 0.3 : 0.2;
      value_at_toggle = last_wheel;
      toggle_ns = Clock().MonotonicNs();
      waiting = true;
      next_toggle += SToNs(0.5 + phase(rng));
    }
    c.seq(++seq);
    c.stamp_ns(Clock().WallNs());
    c.twist().linear_mps().x(target);
    commands->Write(c);
    next += SToNs(1.0 / 50.0);
    // A toggle is sent as soon as it is due, not at the next 50 Hz slot.
    SleepUntilMonotonicNs(std::min(next, next_toggle));
  }
  WheelLatency result;
  result.diagnostics = diagnostics.Get();
  std::lock_guard<std::mutex> lock(m);
  result.noise_radps = noise;
  result.latency_s = Summarise(latencies);
  result.frame_to_state_s = Summarise(frame_to_state);
  return result;
}

double StartToFirstState(dds::Participant& participant, const std::vector<std::string>& vehicle_argv,
                         std::chrono::seconds timeout) {
  std::atomic<int64_t> first_ns{0};
  auto reader = dds::Reader<msg::VehicleStatePubSubType>::Create(
      participant, topics::kState, [&](const msg::VehicleState&, const dds::SampleMeta&) {
        int64_t expected = 0;
        first_ns.compare_exchange_strong(expected, Clock().MonotonicNs());
      });
  if (!reader.ok()) return -1.0;
  const int64_t t0 = Clock().MonotonicNs();
  auto vehicle = testing::Process::Start(vehicle_argv);
  testing::WaitUntil([&] { return first_ns.load() != 0; }, timeout, std::chrono::milliseconds(1));
  return first_ns.load() == 0 ? -1.0 : NsToS(first_ns.load() - t0);
}

}  // namespace rover::bench
