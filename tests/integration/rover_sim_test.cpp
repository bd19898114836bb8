// rover-sim as its own process behind the driver contract: this test plays the vehicle
// (setpoints out on rt/rover/wheel_cmd; frames, truth and terrain in). Frames come at
// the configured rate with increasing seq and stamps, each with its truth; the wheels
// follow a setpoint through the motors' lag; another vehicle's setpoints are ignored;
// when the setpoints stop, the drivers' own watchdog brakes the wheels to zero; the
// fault flags reach the stream.
#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <mutex>
#include <vector>

#include "process.hpp"
#include "rover/common/clock.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover_msgsPubSubTypes.h"

namespace rover::testing {
namespace {

using namespace std::chrono_literals;

// rover-sim's timing in this test, passed on its command line.
constexpr double kRateHz = 200.0;
constexpr double kSetpointTimeoutS = 0.2;
constexpr double kAccelLimitRadps2 = 20.0;

struct Frame {
  uint64_t seq;
  int64_t stamp_ns;
  std::array<double, 6> rate_radps;
  int64_t received_ns;  // monotonic
};

class SimPeer {
 public:
  explicit SimPeer(dds::Participant& p) {
    auto sensors = dds::Reader<msg::SensorFramePubSubType>::Create(
        p, topics::kSensors, [this](const msg::SensorFrame& f, const dds::SampleMeta&) {
          std::lock_guard<std::mutex> lock(m_);
          frames_.push_back(
              {f.seq(), f.stamp_ns(), f.wheel_rate_radps(), SystemClock::Instance().MonotonicNs()});
          frames_valid_ =
              frames_valid_ && f.wheels_valid() && f.imu_body().valid() && f.vehicle_id() == "rover1";
        });
    auto truth = dds::Reader<msg::SimTruthPubSubType>::Create(
        p, topics::kSimTruth, [this](const msg::SimTruth& t, const dds::SampleMeta&) {
          std::lock_guard<std::mutex> lock(m_);
          truth_stamp_by_seq_[t.seq()] = t.stamp_ns();
        });
    auto terrain = dds::Reader<msg::TerrainProfilePubSubType>::Create(
        p, topics::kSimTerrain, [this](const msg::TerrainProfile& t, const dds::SampleMeta&) {
          std::lock_guard<std::mutex> lock(m_);
          terrain_ = t;
          has_terrain_ = true;
        });
    auto writer = dds::Writer<msg::WheelCommandPubSubType>::Create(p, topics::kWheelCmd);
    ok_ = sensors.ok() && truth.ok() && terrain.ok() && writer.ok();
    if (!ok_) return;
    sensors_ = std::move(sensors).value();
    truth_ = std::move(truth).value();
    terrain_reader_ = std::move(terrain).value();
    wheel_cmd_ = std::move(writer).value();
  }

  bool ok() const { return ok_; }
  std::vector<Frame> Frames() {
    std::lock_guard<std::mutex> lock(m_);
    return frames_;
  }
  std::size_t FrameCount() {
    std::lock_guard<std::mutex> lock(m_);
    return frames_.size();
  }
  bool FramesValid() {
    std::lock_guard<std::mutex> lock(m_);
    return frames_valid_;
  }
  std::map<uint64_t, int64_t> Truths() {
    std::lock_guard<std::mutex> lock(m_);
    return truth_stamp_by_seq_;
  }
  bool Terrain(msg::TerrainProfile* out) {
    std::lock_guard<std::mutex> lock(m_);
    if (has_terrain_) *out = terrain_;
    return has_terrain_;
  }
  // Setpoints at 100 Hz (the vehicle's loop rate) for `duration`; the wall time of the
  // last one written.
  int64_t Send(const std::string& vehicle_id, bool enable, double rate_radps,
               std::chrono::milliseconds duration) {
    const auto& clock = SystemClock::Instance();
    msg::WheelCommand c;
    c.vehicle_id(vehicle_id);
    c.enable(enable);
    c.wheel_rate_radps().fill(rate_radps);
    const int64_t end = clock.MonotonicNs() + duration.count() * 1'000'000;
    for (int64_t next = clock.MonotonicNs(); next < end; next += 10'000'000) {
      c.seq(++seq_);
      c.stamp_ns(clock.WallNs());
      wheel_cmd_->Write(c);
      SleepUntilMonotonicNs(next + 10'000'000);
    }
    return c.stamp_ns();
  }
  dds::Writer<msg::WheelCommandPubSubType>& writer() { return *wheel_cmd_; }

 private:
  std::mutex m_;
  std::vector<Frame> frames_;
  bool frames_valid_ = true;
  std::map<uint64_t, int64_t> truth_stamp_by_seq_;
  msg::TerrainProfile terrain_;
  bool has_terrain_ = false;
  uint64_t seq_ = 0;
  bool ok_ = false;
  std::unique_ptr<dds::Writer<msg::WheelCommandPubSubType>> wheel_cmd_;
  std::unique_ptr<dds::Reader<msg::SensorFramePubSubType>> sensors_;
  std::unique_ptr<dds::Reader<msg::SimTruthPubSubType>> truth_;
  std::unique_ptr<dds::Reader<msg::TerrainProfilePubSubType>> terrain_reader_;
};

double MaxAbsRate(const Frame& f) {
  double m = 0.0;
  for (double r : f.rate_radps) m = std::max(m, std::abs(r));
  return m;
}

// The frames received from index `from` on.
std::vector<Frame> Since(const std::vector<Frame>& all, std::size_t from) {
  return {all.begin() + static_cast<std::ptrdiff_t>(std::min(from, all.size())), all.end()};
}

void ExpectStreamHealthy(const std::vector<Frame>& frames, const std::map<uint64_t, int64_t>& truths) {
  ASSERT_GT(frames.size(), 100u);
  std::size_t gaps = 0, with_truth = 0;
  for (std::size_t k = 1; k < frames.size(); ++k) {
    ASSERT_GT(frames[k].seq, frames[k - 1].seq) << "frame " << k;
    ASSERT_GT(frames[k].stamp_ns, frames[k - 1].stamp_ns) << "frame " << k;
    if (frames[k].seq != frames[k - 1].seq + 1) ++gaps;
  }
  for (const Frame& f : frames) {
    const auto it = truths.find(f.seq);
    if (it == truths.end()) continue;
    EXPECT_EQ(it->second, f.stamp_ns) << "truth of frame " << f.seq;
    ++with_truth;
  }
  // Reliable, keep-last histories on a loaded machine: nearly every frame arrives, and
  // nearly every one with its truth.
  EXPECT_LE(gaps, frames.size() / 100 + 1);
  EXPECT_GE(with_truth, frames.size() * 98 / 100);
  const double span_s = NsToS(frames.back().stamp_ns - frames.front().stamp_ns);
  const double rate_hz = static_cast<double>(frames.back().seq - frames.front().seq) / span_s;
  // A quarter off still tells a wrong rate (100 or 400 Hz) from a machine other
  // processes load, where a late wake-up of more than two periods skips a sample.
  EXPECT_NEAR(rate_hz, kRateHz, 0.25 * kRateHz);
}

void ExpectTerrain(SimPeer& peer) {
  msg::TerrainProfile terrain;
  ASSERT_TRUE(WaitUntil([&] { return peer.Terrain(&terrain); }, 5s));
  EXPECT_EQ(terrain.course(), "flat");
  EXPECT_EQ(terrain.vehicle_id(), "rover1");
  ASSERT_FALSE(terrain.x_m().empty());
  EXPECT_EQ(terrain.x_m().size(), terrain.z_m().size());
  EXPECT_LE(terrain.x_m().front(), 0.0);  // relative to the start, which is on the course
}

// From rest toward 2 rad/s: the measured rates rise through the lag at no more than the
// motors' limit, and reach the setpoint.
void ExpectFollowsThroughTheLag(const std::vector<Frame>& drive) {
  ASSERT_GT(drive.size(), 120u);  // 1 s at 200 Hz, less a loaded machine's skipped samples
  std::size_t rising = 0;
  for (std::size_t k = 1; k < drive.size(); ++k) {
    const double r = drive[k].rate_radps[0], prev = drive[k - 1].rate_radps[0];
    // A step lasts from one sample to the next, which the stamps give (to the few
    // microseconds between rover-sim's reads of its two clocks).
    const double dt_s = NsToS(drive[k].stamp_ns - drive[k - 1].stamp_ns);
    EXPECT_LE(r - prev, kAccelLimitRadps2 * (dt_s + 50e-6)) << "seq " << drive[k].seq;
    if (r > 0.05 && r < 1.95) ++rising;
  }
  EXPECT_GE(rising, 10u) << "the wheels jumped to the setpoint";
  EXPECT_NEAR(drive.back().rate_radps[0], 2.0, 0.02);
  EXPECT_NEAR(drive.back().rate_radps[5], 2.0, 0.02);
}

// After the last setpoint (its wall time): turning until the timeout, then braking at
// the motors' limit, at zero once timeout and braking are over. Frame stamps are the
// sample times on the same wall clock, so only the setpoint's delivery and one step
// are slack.
void ExpectBrakesAfterTheTimeout(const std::vector<Frame>& stopping, int64_t last_setpoint_wall_ns) {
  ASSERT_GT(stopping.size(), 100u);
  const double brake_s = 2.0 / kAccelLimitRadps2;
  bool at_zero = false;
  for (const Frame& f : stopping) {
    const double since_s = NsToS(f.stamp_ns - last_setpoint_wall_ns);
    if (since_s < kSetpointTimeoutS - 0.01) {
      EXPECT_GT(f.rate_radps[0], 1.9) << "braked early, " << since_s << " s after the last setpoint";
    }
    if (since_s > kSetpointTimeoutS + brake_s + 0.05) {
      EXPECT_LT(MaxAbsRate(f), 1e-9) << "still turning " << since_s << " s after the last setpoint";
      at_zero = true;
    }
  }
  EXPECT_TRUE(at_zero);
}

TEST(RoverSim, DrivesLikeARealDriver) {
  const int domain = FreshDomainId();
  dds::ParticipantOptions options;
  options.domain_id = domain;
  options.name = "rover_sim_test";
  auto created = dds::Participant::Create(options);
  ASSERT_TRUE(created.ok()) << created.status().message();
  auto participant = std::move(created).value();
  SimPeer peer(*participant);
  ASSERT_TRUE(peer.ok());
  auto sim = Process::Start({ROVER_SIM_BIN, "--domain", std::to_string(domain), "--rate", "200",
                             "--setpoint-timeout", "0.2", "--motor-accel-limit", "20", "--no-sensor-noise",
                             "--course", "flat", "--duration", "60"});
  ASSERT_TRUE(sim);
  ASSERT_TRUE(peer.writer().WaitForReaders(1, 20s)) << sim->LogTail();
  ASSERT_TRUE(WaitUntil([&] { return peer.FrameCount() > 20; }, 20s)) << sim->LogTail();

  // At rest, 2 s of frames: rate, order, truth; the course arrived (transient local).
  const std::size_t rest_from = peer.FrameCount();
  std::this_thread::sleep_for(2s);
  {
    SCOPED_TRACE("at rest");
    ExpectStreamHealthy(Since(peer.Frames(), rest_from), peer.Truths());
  }
  EXPECT_TRUE(peer.FramesValid());
  ExpectTerrain(peer);

  // Another vehicle's setpoints move nothing.
  const std::size_t other_from = peer.FrameCount();
  peer.Send("rover2", true, 3.0, 600ms);
  for (const Frame& f : Since(peer.Frames(), other_from)) ASSERT_LT(MaxAbsRate(f), 1e-9) << "seq " << f.seq;

  // This vehicle's: the wheels follow through the lag; then the setpoints stop.
  const std::size_t drive_from = peer.FrameCount();
  const int64_t last_setpoint_wall_ns = peer.Send("rover1", true, 2.0, 1000ms);
  ExpectFollowsThroughTheLag(Since(peer.Frames(), drive_from));
  const std::size_t stop_from = peer.FrameCount();
  std::this_thread::sleep_for(800ms);
  ExpectBrakesAfterTheTimeout(Since(peer.Frames(), stop_from), last_setpoint_wall_ns);

  // A disabled setpoint brakes too, without waiting for the timeout.
  peer.Send("rover1", true, 2.0, 600ms);
  const std::size_t disable_from = peer.FrameCount();
  peer.Send("rover1", false, 2.0, 400ms);
  const std::vector<Frame> disabled = Since(peer.Frames(), disable_from);
  ASSERT_FALSE(disabled.empty());
  EXPECT_LT(MaxAbsRate(disabled.back()), 1e-9);
  {
    SCOPED_TRACE("whole run");
    ExpectStreamHealthy(Since(peer.Frames(), rest_from), peer.Truths());
  }

  sim->Signal(SIGINT);
  const auto code = sim->Wait(10s);
  ASSERT_TRUE(code.has_value()) << sim->LogTail();
  EXPECT_EQ(*code, 0) << sim->LogTail();
  const std::string log = ReadFile(sim->log_path());
  EXPECT_NE(log.find("frames published"), std::string::npos) << log;
  EXPECT_NE(log.find("of other vehicles ignored"), std::string::npos) << log;
}

// The fault flags reach the stream: a fifth of the frames dropped (seq gaps, the truth
// still for every frame), wheel 2's encoder stuck from the start while the others turn.
TEST(RoverSim, FaultFlagsShapeTheStream) {
  const int domain = FreshDomainId();
  dds::ParticipantOptions options;
  options.domain_id = domain;
  options.name = "rover_sim_test";
  auto created = dds::Participant::Create(options);
  ASSERT_TRUE(created.ok()) << created.status().message();
  auto participant = std::move(created).value();
  SimPeer peer(*participant);
  ASSERT_TRUE(peer.ok());
  auto sim =
      Process::Start({ROVER_SIM_BIN, "--domain", std::to_string(domain), "--no-sensor-noise", "--duration",
                      "60", "--fault-drop", "0.2", "--fault-stuck-encoder", "2", "--fault-stuck-at", "0"});
  ASSERT_TRUE(sim);
  ASSERT_TRUE(peer.writer().WaitForReaders(1, 20s)) << sim->LogTail();
  ASSERT_TRUE(WaitUntil([&] { return peer.FrameCount() > 20; }, 20s)) << sim->LogTail();
  const std::size_t from = peer.FrameCount();
  peer.Send("rover1", true, 1.0, 1500ms);
  const std::vector<Frame> frames = Since(peer.Frames(), from);
  ASSERT_GT(frames.size(), 100u);
  const double span = static_cast<double>(frames.back().seq - frames.front().seq + 1);
  EXPECT_NEAR(static_cast<double>(frames.size()) / span, 0.8, 0.06);
  EXPECT_NEAR(frames.back().rate_radps[0], 1.0, 0.02);
  for (const Frame& f : frames) EXPECT_EQ(f.rate_radps[2], 0.0) << "seq " << f.seq;
  std::this_thread::sleep_for(300ms);  // the last truths' delivery
  const auto truths = peer.Truths();
  for (uint64_t seq = frames.front().seq; seq <= frames.back().seq; ++seq) {
    EXPECT_EQ(truths.count(seq), 1u) << "no truth for seq " << seq;
  }
  sim->Signal(SIGTERM);
  const auto code = sim->Wait(10s);
  ASSERT_TRUE(code.has_value()) << sim->LogTail();
  EXPECT_EQ(*code, 0) << sim->LogTail();
}

}  // namespace
}  // namespace rover::testing
