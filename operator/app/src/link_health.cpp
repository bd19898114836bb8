#include "rover/operator/link_health.hpp"

#include <algorithm>

namespace rover::op {

RateMeter::RateMeter(double window_s)
    : window_ns_(std::max<int64_t>(1, static_cast<int64_t>(window_s * 1e9))) {}

void RateMeter::Add(int64_t mono_ns) {
  times_ns_.push_back(mono_ns);
  ++total_;
  Expire(mono_ns);
}

void RateMeter::Expire(int64_t now_mono_ns) {
  while (!times_ns_.empty() && times_ns_.front() <= now_mono_ns - window_ns_) {
    times_ns_.pop_front();
  }
}

double RateMeter::RateHz(int64_t now_mono_ns) {
  Expire(now_mono_ns);
  return static_cast<double>(times_ns_.size()) / (static_cast<double>(window_ns_) * 1e-9);
}

LinkMonitor::LinkMonitor(double lost_timeout_s, double rate_window_s)
    : timeout_ns_(static_cast<int64_t>(lost_timeout_s * 1e9)), rate_(rate_window_s) {}

LinkEvent LinkMonitor::OnState(int64_t receive_mono_ns, int64_t receive_wall_ns, int64_t stamp_ns,
                               double command_age_s) {
  rate_.Add(receive_mono_ns);
  last_mono_ns_ = receive_mono_ns;
  latency_s_ = static_cast<double>(receive_wall_ns - stamp_ns) * 1e-9;
  command_age_s_ = command_age_s;
  if (lost_) {
    lost_ = false;
    latency_max_s_ = latency_s_;
    return LinkEvent::kRestored;
  }
  latency_max_s_ = std::max(latency_max_s_, latency_s_);
  return LinkEvent::kNone;
}

LinkEvent LinkMonitor::Update(int64_t now_mono_ns) {
  if (!last_mono_ns_ || lost_) return LinkEvent::kNone;
  if (now_mono_ns - *last_mono_ns_ > timeout_ns_) {
    lost_ = true;
    ++lost_events_;
    return LinkEvent::kLost;
  }
  return LinkEvent::kNone;
}

LinkSnapshot LinkMonitor::Snapshot(int64_t now_mono_ns) {
  LinkSnapshot s;
  s.ever_received = last_mono_ns_.has_value();
  s.lost = lost_;
  s.state_rate_hz = rate_.RateHz(now_mono_ns);
  s.state_age_s = last_mono_ns_ ? static_cast<double>(now_mono_ns - *last_mono_ns_) * 1e-9 : -1.0;
  s.latency_s = latency_s_;
  s.latency_max_s = latency_max_s_;
  s.command_age_s = command_age_s_;
  s.states_received = rate_.total();
  s.lost_events = lost_events_;
  return s;
}

}  // namespace rover::op
