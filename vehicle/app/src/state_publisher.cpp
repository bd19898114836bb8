#include "state_publisher.hpp"

#include <mutex>

#include "convert.hpp"

namespace rover::vehicle {

StatePublisher::StatePublisher(const VehicleConfig& config, VehicleEndpoints& endpoints,
                               const char* plant_kind, const sim::GroundTruth* truth, const Clock& clock,
                               SimTruthPublisher& sim_truth)
    : config_(config),
      endpoints_(endpoints),
      plant_kind_(plant_kind),
      truth_(truth),
      clock_(clock),
      sim_truth_(sim_truth),
      thread_([this] { Loop(); }) {}

StatePublisher::~StatePublisher() {
  {
    std::lock_guard<rover::PiMutex> lock(mutex_);
    stop_ = true;
  }
  ready_.notify_one();
  thread_.join();
}

// The loop's side: a copy under the lock, then a wake-up.
void StatePublisher::PostState(const CycleOutput& out) {
  {
    std::lock_guard<rover::PiMutex> lock(mutex_);
    state_.cycle = out;
    state_.has_truth = truth_ != nullptr;
    if (state_.has_truth) state_.truth = *truth_;
    state_.stamp_ns = clock_.WallNs();
    state_.seq = ++state_seq_;
    state_pending_ = true;
  }
  ready_.notify_one();
}

void StatePublisher::PostDiagnostics(const LoopDiagnostics& diagnostics) {
  {
    std::lock_guard<rover::PiMutex> lock(mutex_);
    diag_ = diagnostics;
    diag_pending_ = true;
  }
  ready_.notify_one();
}

void StatePublisher::Loop() {
  Snapshot snap;
  LoopDiagnostics loop;
  for (;;) {
    bool state_due = false;
    bool diag_due = false;
    {
      std::unique_lock<rover::PiMutex> lock(mutex_);
      ready_.wait(lock, [&] { return state_pending_ || diag_pending_ || stop_; });
      if (!state_pending_ && !diag_pending_) return;  // stopping, all written
      if ((state_due = state_pending_)) snap = state_;
      if ((diag_due = diag_pending_)) loop = diag_;
      state_pending_ = diag_pending_ = false;
    }
    if (state_due) Write(snap);
    if (diag_due) Write(loop, snap);
  }
}

void StatePublisher::Write(Snapshot& snap) {
  ComputeMonitoring(config_, &snap.cycle);
  const StateExtras extras{snap.stamp_ns, snap.seq, snap.has_truth ? &snap.truth : nullptr};
  ToIdl(config_, snap.cycle, extras, &state_msg_);
  // The truth this state was taken with, same stamp and seq (readers join on them),
  // written BEFORE the state: when the vehicle exits right after its last state, a
  // recorder may miss the last sample of either topic, and so a recorded state without
  // its truth would be a recording that cannot be scored.
  if (snap.has_truth) {
    sim_truth_.Publish(snap.truth, snap.stamp_ns, snap.seq);
    sim_truth_.Score(snap.truth, snap.cycle);
  }
  endpoints_.state->Write(state_msg_);
  if (endpoints_.ros) endpoints_.ros->PublishState(snap.cycle, snap.stamp_ns);
}

void StatePublisher::Write(const LoopDiagnostics& loop, const Snapshot& latest) {
  ToIdl(config_, loop, plant_kind_, ++diag_seq_, &diag_msg_);
  sim_truth_.AddDiagnostics(&diag_msg_);
  endpoints_.diagnostics->Write(diag_msg_);
  if (endpoints_.ros) {
    endpoints_.ros->PublishDiagnostics(loop, latest.cycle, plant_kind_, loop.stamp_ns);
  }
}

}  // namespace rover::vehicle
