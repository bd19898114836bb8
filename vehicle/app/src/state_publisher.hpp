#pragma once
// rt/rover/state and rt/rover/diagnostics (and the ROS 2 outputs) from their own
// thread at normal priority (docs/CONTROL.md "The loop and its threads"): the forward
// model and traction ellipsoid the state needs (monitoring, no control decision
// depends on them), the IDL conversion and the DDS writes stay out of the control
// loop. The loop posts a copy of the cycle's output; a slow writer only ever sees the
// newest one. The destructor writes what is still pending, then joins the thread.
#include <condition_variable>
#include <cstdint>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "endpoints.hpp"
#include "rover/vehicle/loop.hpp"
#include "rover/common/clock.hpp"
#include "rover/common/pi_mutex.hpp"
#include "rover/ros/odometry.hpp"
#include "rover/vehicle/assistance.hpp"
#include "rover/vehicle/config.hpp"
#include "rover/vehicle/cycle.hpp"
#include "rover/vehicle/plant_registry.hpp"

namespace rover::vehicle {

class StatePublisher final : public StateSink {
 public:
  /// `endpoints` and `tap` (what the plant publishes with each state, nullptr for
  /// none) must outlive it.
  /// `controller` takes the speed assistance's limit (assist.speed_assist).
  StatePublisher(const VehicleConfig& config, VehicleEndpoints& endpoints, const char* plant_kind,
                 const Clock& clock, StateTap* tap, control::Controller& controller);
  ~StatePublisher() override;
  StatePublisher(const StatePublisher&) = delete;
  StatePublisher& operator=(const StatePublisher&) = delete;

  void PostState(const CycleOutput& out) override;
  void PostDiagnostics(const LoopDiagnostics& diagnostics) override;

 private:
  struct Snapshot {
    CycleOutput cycle;
    int64_t stamp_ns = 0;
    uint64_t seq = 0;
  };
  void Loop();
  void Write(Snapshot& snap);
  void Write(const LoopDiagnostics& loop, const Snapshot& latest);
  /// The memory takes every state's estimate; a due prediction is published (and its
  /// warning logged once per event).
  void Assist(const Snapshot& snap);
  void LogJointZero(const estimator::JointZero& zero);

  const VehicleConfig& config_;
  VehicleEndpoints& endpoints_;
  const char* plant_kind_;
  const Clock& clock_;
  StateTap* tap_;
  control::Controller& controller_;
  uint64_t state_seq_ = 0;     // loop thread
  const uint64_t decimation_;  // every Nth state to rt/rover/state/decimated
  // The mailbox between the loop and the thread.
  rover::PiMutex mutex_;
  std::condition_variable_any ready_;
  bool stop_ = false;
  bool state_pending_ = false;
  bool diag_pending_ = false;
  Snapshot state_;
  LoopDiagnostics diag_;
  // The thread's own.
  ros::WheelOdometry odometry_;
  msg::VehicleState state_msg_;
  msg::Diagnostics diag_msg_;
  Assistance assistance_;
  msg::Prediction prediction_msg_;
  uint64_t prediction_seq_ = 0;
  std::vector<std::pair<std::string, std::string>> tap_values_;
  uint64_t diag_seq_ = 0;
  long inertial_restarts_ = 0;  ///< the estimator's count last logged
  bool joint_zero_logged_ = false;
  std::thread thread_;  // last: starts once everything above exists
};

}  // namespace rover::vehicle
