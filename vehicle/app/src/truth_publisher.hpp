#pragma once
// rt/rover/sim/truth and the in-process gamma error of the vehicle's estimate, when
// the plant is the built-in simulator (docs/ROS2.md "Simulator truth"). With a plant
// that knows no truth (real drivers) it is inert: no writer, so the topic does not
// exist, and nothing is scored.
//
// Threads: Publish, Score and AddDiagnostics run on the state thread, LogSummary on it
// or at shutdown (a short priority-inheriting lock guards the figure).
#include <chrono>
#include <memory>
#include <string>

#include "rover/common/pi_mutex.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover/sim/gamma_error.hpp"
#include "rover/sim/simulator.hpp"
#include "rover/vehicle/config.hpp"
#include "rover/vehicle/cycle.hpp"
#include "rover_msgsPubSubTypes.h"

namespace rover::vehicle {

class SimTruthPublisher {
 public:
  /// `truth` is the plant's (Plant::Truth(), nullptr for real drivers), read by the
  /// state thread with each state. The writer's error when it cannot be created.
  [[nodiscard]] static Result<std::unique_ptr<SimTruthPublisher>> Create(dds::Participant& participant,
                                                                         const VehicleConfig& config,
                                                                         const sim::GroundTruth* truth);

  /// Waits (at most kFlushTimeout) until the matched reliable readers, a recorder,
  /// acknowledged every truth written: the last truth, written right before the
  /// shutdown state, was otherwise lost with the writer in about 1 of 6 runs of
  /// sim_truth_test (docs/ROS2.md "Simulator truth").
  ~SimTruthPublisher();
  SimTruthPublisher(const SimTruthPublisher&) = delete;
  SimTruthPublisher& operator=(const SimTruthPublisher&) = delete;

  static constexpr std::chrono::milliseconds kFlushTimeout{1000};

  [[nodiscard]] bool active() const { return truth_ != nullptr; }

  /// State thread, for every state it publishes: scores the state's estimate against
  /// the truth taken with it. Scored on the published states (the state rate, not every
  /// cycle), so that a reader of a recording, which holds exactly these pairs, computes
  /// the same figure; per cycle the figure also caught one-cycle estimate outliers that
  /// no recording can show (docs/ROS2.md, "Simulator truth").
  void Score(const sim::GroundTruth& truth, const CycleOutput& out);

  /// State thread, right before the VehicleState of this stamp and seq is written:
  /// the truth that state was taken with.
  void Publish(const sim::GroundTruth& truth, int64_t stamp_ns, uint64_t seq);

  /// Appends the run's gamma error so far to rt/rover/diagnostics' values
  /// (sim_gamma_rms_deg_{front,central,rear}, sim_gamma_samples, sim_gamma_excluded).
  void AddDiagnostics(msg::Diagnostics* diag) const;

  /// Logs the run's gamma error (at shutdown).
  void LogSummary() const;

  /// The run's gamma error so far, pods in the wire order [front, central, rear].
  [[nodiscard]] sim::GammaErrorSummary Summary() const;

 private:
  SimTruthPublisher(const VehicleConfig& config, const sim::GroundTruth* truth)
      : config_(config), truth_(truth) {}

  VehicleConfig config_;
  const sim::GroundTruth* truth_;
  std::unique_ptr<dds::Writer<msg::SimTruthPubSubType>> writer_;
  msg::SimTruth msg_;
  mutable PiMutex mutex_;  ///< guards accumulator_ (loop thread writes, state thread reads)
  sim::GammaErrorAccumulator accumulator_;
};

}  // namespace rover::vehicle
