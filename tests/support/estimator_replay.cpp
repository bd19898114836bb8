// A recorded closed-loop run replayed offline: its sensor frames, as the recorder got
// them (on loopback, what the vehicle got), from the frame the vehicle's stream started
// at, through the vehicle's frame gate and its estimator, built from the vehicle's
// config as rover-vehicle builds them; the replayed contact angles scored against the
// recorded truth on the same states and by the same rules as the run's own score
// (tests/support/run_score.hpp). The replay is deterministic: one run of the live
// stack, studied frame by frame, with or without a change to the estimator. Needs
// rt/rover/sensors, rt/rover/state, rt/rover/sim/truth and rt/rover/diagnostics in the
// recording (bench/closed_loop_dds --record-plant records them).
#include <CLI/CLI.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "rover/common/units.hpp"
#include "rover/hw/wire.hpp"
#include "rover/idl/topics.hpp"
#include "rover/mcap/reader.hpp"
#include "rover/sim/gamma_error.hpp"
#include "rover/vehicle/config.hpp"
#include "rover/vehicle/estimator_source.hpp"
#include "rover/vehicle/frame_gate.hpp"
#include "rover_msgsPubSubTypes.h"
#include "run_score.hpp"

namespace {

using namespace rover;

struct Recording {
  std::vector<msg::SensorFrame> frames;      ///< by receive time
  std::map<uint64_t, msg::SimTruth> truths;  ///< by seq
  struct State {
    bool driving = false;
    std::array<double, 3> gamma_rad{};  ///< [front, central, rear] as the vehicle published it
  };
  std::map<uint64_t, State> states;  ///< the recorded states, by sensor_seq (the first of each)
  std::size_t undecodable = 0;       ///< messages that are not their topic's type
};

bool Read(const std::string& path, const std::string& vehicle_id, Recording* r) {
  mcap::Reader reader;
  const Status opened = reader.Open(path);
  if (!opened.ok()) {
    std::fprintf(stderr, "estimator_replay: %s\n", opened.ToString().c_str());
    return false;
  }
  mcap::ReadMessagesOptions options;
  options.topics = {std::string(topics::kSensors.name), std::string(topics::kSimTruth.name),
                    std::string(topics::kState.name)};
  const Status read = reader.ReadMessages(options, [&](const mcap::MessageView& m) {
    if (m.channel.topic == topics::kSensors.name) {
      msg::SensorFrame f;
      if (!testing::DecodeCdr<msg::SensorFramePubSubType>(m, &f)) {
        ++r->undecodable;
      } else if (f.vehicle_id() == vehicle_id) {
        r->frames.push_back(f);
      }
    } else if (m.channel.topic == topics::kSimTruth.name) {
      msg::SimTruth t;
      if (testing::DecodeCdr<msg::SimTruthPubSubType>(m, &t) && t.vehicle_id() == vehicle_id) {
        r->truths[t.seq()] = t;
      }
    } else {
      msg::VehicleState s;
      if (testing::DecodeCdr<msg::VehicleStatePubSubType>(m, &s) && s.vehicle_id() == vehicle_id) {
        const bool driving = testing::IsDriving(s);
        r->states.emplace(
            s.sensor_seq(),
            Recording::State{driving, {s.front().gamma_rad(), s.gamma0_rad(), s.rear().gamma_rad()}});
      }
    }
    return true;
  });
  if (!read.ok()) {
    std::fprintf(stderr, "estimator_replay: %s\n", read.ToString().c_str());
    return false;
  }
  if (r->frames.empty() || r->truths.empty()) {
    std::fprintf(
        stderr,
        "estimator_replay: %s has no %s or no %s of %s (record with closed_loop_dds --record-plant); %zu "
        "sensor frames did not decode (recorded with another version of the type?)\n",
        path.c_str(), std::string(topics::kSensors.name).c_str(), std::string(topics::kSimTruth.name).c_str(),
        vehicle_id.c_str(), r->undecodable);
    return false;
  }
  return true;
}

struct TraceWindow {
  double from_s = 0.0;
  double to_s = -1.0;  ///< empty by default
};

// One frame: the truth, the replayed estimate, and what the vehicle published for this
// frame if a state names it ("-" otherwise), gamma [deg] front / central / rear.
void PrintTrace(const msg::SimTruth& t, const hw::SensorFrame& frame, const vehicle::ConfigurationEstimate& e,
                const Recording::State* recorded) {
  std::printf("t %.3f seq %llu dt %.4f x %.3f  truth %7.2f %7.2f %7.2f  replayed %7.2f %7.2f %7.2f",
              t.sim_time_s(), static_cast<unsigned long long>(frame.seq), frame.dt_s, t.course_x_m(),
              RadToDeg(t.front().gamma_rad()), RadToDeg(t.gamma0_rad()), RadToDeg(t.rear().gamma_rad()),
              RadToDeg(e.front.gamma_rad), RadToDeg(e.config.gamma0_rad), RadToDeg(e.rear.gamma_rad));
  if (recorded != nullptr) {
    std::printf("  recorded %7.2f %7.2f %7.2f", RadToDeg(recorded->gamma_rad[0]),
                RadToDeg(recorded->gamma_rad[1]), RadToDeg(recorded->gamma_rad[2]));
  } else {
    std::printf("  recorded -");
  }
  // The truth's velocity of O in the level frame (forward, up: as v_O_H), from its
  // twist in B and attitude.
  const Eigen::Quaterniond q_WB(t.orientation_wb().w(), t.orientation_wb().x(), t.orientation_wb().y(),
                                t.orientation_wb().z());
  const Eigen::Vector3d v_W = q_WB * Eigen::Vector3d(t.twist().linear_mps().x(), t.twist().linear_mps().y(),
                                                     t.twist().linear_mps().z());
  const Eigen::Vector3d x_W = q_WB * Eigen::Vector3d::UnitX();
  const double v_fwd = std::hypot(x_W.x(), x_W.y()) > 1e-9
                           ? (v_W.x() * x_W.x() + v_W.y() * x_W.y()) / std::hypot(x_W.x(), x_W.y())
                           : 0.0;
  std::printf("  v_O_H %.3f %.3f (truth %.3f %.3f)  slipping %d%d%d  central %s  z_O %.4f pitch %.3f\n",
              e.v_O_H_mps[0], e.v_O_H_mps[1], v_fwd, v_W.z(), static_cast<int>(e.slipping[1]),
              static_cast<int>(e.slipping[0]), static_cast<int>(e.slipping[2]),
              t.in_contact()[1] ? "down" : "lifted", t.position_w_m().z(),
              RadToDeg(std::asin(std::clamp(x_W.z(), -1.0, 1.0))));
}

// Gate, estimator and score over every frame from `first_seq` on (where the vehicle's
// stream started: the estimator's state depends on where it started), in the order the
// recorder got them.
sim::GammaErrorSummary Replay(const Recording& r, const vehicle::VehicleConfig& config, uint64_t first_seq,
                              const TraceWindow& trace, vehicle::FrameGateCounters* gate_counters,
                              uint64_t* first_replayed_seq) {
  vehicle::FrameGateOptions gate_options;
  gate_options.nominal_period_s = 1.0 / config.frame_rate_hz;
  vehicle::FrameGate gate(gate_options);
  const auto estimator = vehicle::MakeEstimatorSource(config);
  sim::GammaErrorAccumulator acc;
  double last_time_s = -1.0;
  for (const msg::SensorFrame& wire : r.frames) {
    if (wire.seq() < first_seq) continue;
    if (*first_replayed_seq == 0) *first_replayed_seq = wire.seq();
    hw::SensorFrame frame = hw::FromWire(wire);
    if (gate.Admit(&frame) != vehicle::FrameVerdict::kAccepted) continue;
    estimator->Update(frame);
    const auto truth = r.truths.find(frame.seq);
    if (truth == r.truths.end()) continue;
    const msg::SimTruth& t = truth->second;
    const vehicle::ConfigurationEstimate& e = estimator->Estimate();
    const auto state = r.states.find(frame.seq);
    const Recording::State* recorded = state == r.states.end() ? nullptr : &state->second;
    if (t.sim_time_s() >= trace.from_s && t.sim_time_s() <= trace.to_s) PrintTrace(t, frame, e, recorded);
    // The run's own score takes the states the vehicle published while driving, once each.
    if (recorded == nullptr || !recorded->driving || !(t.sim_time_s() > last_time_s)) continue;
    last_time_s = t.sim_time_s();
    acc.Add(t.sim_time_s(), {t.front().gamma_rad(), t.gamma0_rad(), t.rear().gamma_rad()},
            {e.front.gamma_rad, e.config.gamma0_rad, e.rear.gamma_rad},
            {t.in_contact()[0], t.in_contact()[1], t.in_contact()[2]});
  }
  *gate_counters = gate.counters();
  return acc.Summary();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "estimator_replay: a recorded run's sensor frames through the vehicle's gate and estimator, "
      "scored against the recorded truth",
      "estimator_replay"};
  std::string recording;
  std::string config_path = "config/vehicle.toml";
  std::string vehicle_id = "rover1";
  TraceWindow trace;
  app.add_option("recording", recording,
                 "an MCAP recording with rt/rover/sensors, rt/rover/state and the truth")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--config", config_path, "the vehicle's config file (its estimator and frame rate)")
      ->check(CLI::ExistingFile);
  app.add_option("--vehicle-id", vehicle_id, "whose frames to replay");
  app.add_option("--trace-from", trace.from_s, "print every frame from this simulated time [s]");
  app.add_option("--trace-to", trace.to_s, "... up to this one [s]");
  CLI11_PARSE(app, argc, argv);

  vehicle::VehicleConfig config;
  // The config and the files it names (its IMU calibration), as rover-vehicle loads them.
  if (const Status loaded = vehicle::LoadVehicleConfigFile(config_path, &config); !loaded.ok()) {
    std::fprintf(stderr, "estimator_replay: %s\n", loaded.ToString().c_str());
    return 2;
  }
  if (const Status named = vehicle::LoadReferencedFiles(&config); !named.ok()) {
    std::fprintf(stderr, "estimator_replay: %s\n", named.ToString().c_str());
    return 2;
  }
  Recording r;
  if (!Read(recording, vehicle_id, &r)) return 1;
  // The vehicle's own gate, from its last diagnostics: where its stream started, and what
  // it missed (a frame the recorder got and the vehicle did not makes the replay another
  // run than the recorded one).
  const testing::PlantStream plant = testing::ReadPlantStream(recording);
  const uint64_t first_seq = plant.Counter("plant_frames_first_seq");
  std::printf(
      "the vehicle's gate (its last diagnostics): first seq %llu, accepted %llu, missed %llu, overflowed "
      "%llu\n",
      static_cast<unsigned long long>(first_seq),
      static_cast<unsigned long long>(plant.Counter("plant_frames_accepted")),
      static_cast<unsigned long long>(plant.Counter("plant_frames_missed")),
      static_cast<unsigned long long>(plant.Counter("plant_frames_overflowed")));
  vehicle::FrameGateCounters gate{};
  uint64_t first_replayed = 0;
  const sim::GammaErrorSummary replayed = Replay(r, config, first_seq, trace, &gate, &first_replayed);
  // Frames of the vehicle's stream that the recording lacks at its start (the recorder
  // matched later) count as missed: the estimator's start (its IMU calibration at rest)
  // then ran on other frames, and the replay is another run.
  const uint64_t missed_at_start = first_replayed > first_seq ? first_replayed - first_seq : 0;
  if (missed_at_start > 0) {
    std::printf("the recording begins %llu sensor samples after the vehicle's stream began\n",
                static_cast<unsigned long long>(missed_at_start));
  }
  const testing::RunScore recorded = testing::ScoreRecording(recording, vehicle_id);
  std::printf("frames %zu: accepted %llu, missed %llu, bridged %llu, old seq %llu\n", r.frames.size(),
              static_cast<unsigned long long>(gate.accepted),
              static_cast<unsigned long long>(gate.missed + missed_at_start),
              static_cast<unsigned long long>(gate.gaps_bridged),
              static_cast<unsigned long long>(gate.rejected_old_seq));
  const auto& g = recorded.gamma;
  std::printf(
      "gamma rms [deg] front / central / rear: replayed %.2f / %.2f / %.2f (max %.1f / %.1f / %.1f), "
      "recorded %.2f / %.2f / %.2f (max %.1f / %.1f / %.1f)\n",
      replayed.rms_deg[0], replayed.rms_deg[1], replayed.rms_deg[2], replayed.max_abs_deg[0],
      replayed.max_abs_deg[1], replayed.max_abs_deg[2], g.rms_deg[0], g.rms_deg[1], g.rms_deg[2],
      g.max_abs_deg[0], g.max_abs_deg[1], g.max_abs_deg[2]);
  return 0;
}
