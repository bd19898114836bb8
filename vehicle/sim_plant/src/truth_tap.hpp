#pragma once
// rt/rover/sim/truth and the in-process gamma error of the vehicle's estimate, from the
// in-process simulator (docs/ROS2.md "Simulator truth"): for each published state, the
// truth at the instant of the newest sensor frame its estimate saw (the state's
// sensor_seq), with that frame's stamp and seq, and the state's estimate scored
// against it. The vehicle hands it its states and never reads the truth.
//
// Threads: OnState and AddDiagnostics run on the state thread, LogSummary on it or at
// shutdown (a short priority-inheriting lock guards the figure).
#include <chrono>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "rover/common/pi_mutex.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover/sim/gamma_error.hpp"
#include "rover/sim/sim_plant.hpp"
#include "rover/vehicle/plant_registry.hpp"
#include "rover_msgsPubSubTypes.h"

namespace rover::sim_plant {

class SimTruthTap final : public vehicle::StateTap {
 public:
  /// The writer's error when it cannot be created. `plant` must outlive the tap.
  [[nodiscard]] static Result<std::unique_ptr<SimTruthTap>> Create(dds::Participant& participant,
                                                                   const std::string& vehicle_id,
                                                                   const sim::SimPlant& plant);

  /// Waits (at most kFlushTimeout) until the matched reliable readers, a recorder,
  /// acknowledged every truth written: otherwise the last truth, written right before
  /// the shutdown state, can be lost with the writer (docs/ROS2.md "Simulator truth").
  ~SimTruthTap() override;
  SimTruthTap(const SimTruthTap&) = delete;
  SimTruthTap& operator=(const SimTruthTap&) = delete;

  static constexpr std::chrono::milliseconds kFlushTimeout{1000};

  void OnState(const vehicle::CycleOutput& out, int64_t stamp_ns) override;
  /// sim_gamma_rms_deg_{front,central,rear}, sim_gamma_samples, sim_gamma_excluded.
  void AddDiagnostics(std::vector<std::pair<std::string, std::string>>* values) const override;
  void LogSummary() const override;

  /// The run's gamma error so far, pods in the wire order [front, central, rear].
  [[nodiscard]] sim::GammaErrorSummary Summary() const;

 private:
  SimTruthTap(std::string vehicle_id, const sim::SimPlant& plant)
      : vehicle_id_(std::move(vehicle_id)), plant_(plant) {}
  /// Scored on the published states (the state rate, not every cycle), so that a reader
  /// of a recording, which holds exactly these pairs, computes the same figure.
  void Score(const sim::GroundTruth& truth, const vehicle::CycleOutput& out);

  std::string vehicle_id_;
  const sim::SimPlant& plant_;
  std::unique_ptr<dds::Writer<msg::SimTruthPubSubType>> writer_;
  msg::SimTruth msg_;
  sim::GroundTruth truth_;  ///< the state thread's copy
  uint64_t last_seq_ = 0;
  uint64_t missing_ = 0;   ///< states whose frame's truth had left the plant's history
  mutable PiMutex mutex_;  ///< guards accumulator_
  sim::GammaErrorAccumulator accumulator_;
};

}  // namespace rover::sim_plant
