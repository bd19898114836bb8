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

namespace {

/// What the command -> wheel measurement shares between the DDS listener threads
/// (states, setpoints, frames) and the command loop.
class WheelLatencyProbe {
 public:
  explicit WheelLatencyProbe(double moved_radps) : moved_radps_(moved_radps) {}

  void OnState(const msg::VehicleState& s, int64_t now_ns) {
    const uint64_t k = s.sensor_seq();
    std::lock_guard<std::mutex> lock(m_);
    if (k == 0 || k == last_state_frame_) return;
    last_state_frame_ = k;
    const int64_t sent = frame_sent_ns_[k % frame_sent_ns_.size()].load();
    if (sent > 0 && toggle_ns_ != 0) frame_to_state_.push_back(NsToS(now_ns - sent));
  }

  void OnFrame(uint64_t seq, int64_t sent_ns) { frame_sent_ns_[seq % frame_sent_ns_.size()].store(sent_ns); }

  void OnSetpoint(const msg::WheelCommand& w, int64_t now_ns) {
    std::lock_guard<std::mutex> lock(m_);
    // Steady command, ramp long done (it takes 0.15 s): the setpoints' own jitter.
    // Disabled setpoints (the vehicle stopped: its sensor frames went stale on a loaded
    // machine) are not jitter.
    if (!waiting_ && toggle_ns_ != 0 && NsToS(now_ns - toggle_ns_) > 0.3 && w.enable() && last_enable_) {
      noise_ = std::max(noise_, std::abs(w.wheel_rate_radps()[0] - last_wheel_));
    }
    last_enable_ = w.enable();
    last_wheel_ = w.wheel_rate_radps()[0];
    // The first setpoint that moved toward the new target. The rate limit allows
    // 3.3 rad/s^2 on this wheel, so a command applied dt after the previous
    // application moves it by 3.3 dt: the threshold must be far below one loop
    // period's step (0.033 rad/s) or the event path's first setpoint is missed,
    // and above the setpoints' jitter at a steady command (reported).
    const double toward = (target_ > 0.25 ? 1.0 : -1.0) * (last_wheel_ - value_at_toggle_);
    if (waiting_ && toward > moved_radps_) {
      latencies_.push_back(NsToS(now_ns - toggle_ns_));
      waiting_ = false;
    }
  }

  /// Switches vx between 0.2 and 0.3 m/s at now_ns and returns the new target.
  double Toggle(int64_t now_ns) {
    std::lock_guard<std::mutex> lock(m_);
    target_ = target_ == 0.2 ? 0.3 : 0.2;
    value_at_toggle_ = last_wheel_;
    toggle_ns_ = now_ns;
    waiting_ = true;
    return target_;
  }

  void Fill(WheelLatency* out) {
    std::lock_guard<std::mutex> lock(m_);
    out->noise_radps = noise_;
    out->latency_s = Summarise(latencies_);
    out->frame_to_state_s = Summarise(frame_to_state_);
  }

 private:
  const double moved_radps_;
  std::mutex m_;
  double last_wheel_ = 0.0;
  std::vector<double> latencies_;
  int64_t toggle_ns_ = 0;
  double value_at_toggle_ = 0.0;
  double target_ = 0.2;
  bool waiting_ = false;
  double noise_ = 0.0;
  bool last_enable_ = false;
  // Frame seq -> when it was written (a ring: a state names a frame of the last 50 ms).
  std::array<std::atomic<int64_t>, 1024> frame_sent_ns_{};
  std::vector<double> frame_to_state_;
  uint64_t last_state_frame_ = 0;
};

/// Where the probe hears setpoints and frames: this process as the drivers, or,
/// beside rover-sim, readers of what crosses the wire.
struct PlantTap {
  std::unique_ptr<testing::FakeDrivers> drivers;
  std::unique_ptr<dds::Reader<msg::WheelCommandPubSubType>> setpoints;
  std::unique_ptr<dds::Reader<msg::SensorFramePubSubType>> frames;
};

/// The tap, or the reason there is none.
std::string ConnectPlantTap(dds::Participant& participant, bool over_sim, WheelLatencyProbe& probe,
                            PlantTap* tap) {
  if (!over_sim) {
    tap->drivers = std::make_unique<testing::FakeDrivers>(
        participant, [&probe](const msg::WheelCommand& w, int64_t now) { probe.OnSetpoint(w, now); }, 200.0,
        [&probe](uint64_t seq, int64_t sent_ns) { probe.OnFrame(seq, sent_ns); });
    return tap->drivers->ok() ? std::string() : tap->drivers->error();
  }
  auto s = dds::Reader<msg::WheelCommandPubSubType>::Create(
      participant, topics::kWheelCmd, [&probe](const msg::WheelCommand& w, const dds::SampleMeta&) {
        probe.OnSetpoint(w, Clock().MonotonicNs());
      });
  auto f = dds::Reader<msg::SensorFramePubSubType>::Create(
      participant, topics::kSensors, [&probe](const msg::SensorFrame& frame, const dds::SampleMeta&) {
        probe.OnFrame(frame.seq(), Clock().MonotonicNs());
      });
  if (!s.ok()) return s.status().message();
  if (!f.ok()) return f.status().message();
  tap->setpoints = std::move(s).value();
  tap->frames = std::move(f).value();
  return {};
}

}  // namespace

WheelLatency MeasureCommandToWheel(dds::Participant& participant, const WheelLatencyOptions& options) {
  LatestDiagnostics diagnostics(participant);
  WheelLatencyProbe probe(options.moved_radps);
  auto states = dds::Reader<msg::VehicleStatePubSubType>::Create(
      participant, topics::kState, [&probe](const msg::VehicleState& s, const dds::SampleMeta&) {
        probe.OnState(s, Clock().MonotonicNs());
      });
  const bool over_sim = !options.sim_argv.empty();
  PlantTap tap;
  const std::string error = ConnectPlantTap(participant, over_sim, probe, &tap);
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
  double target = 0.2;
  while (NsToS(Clock().MonotonicNs() - start) < options.seconds) {
    const int64_t now = Clock().MonotonicNs();
    if (now >= next_toggle) {
      target = probe.Toggle(Clock().MonotonicNs());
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
  probe.Fill(&result);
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
