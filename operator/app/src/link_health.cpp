#include "rover/operator/link_health.hpp"

#include <algorithm>
#include <cstddef>

#include "rover/common/format.hpp"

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

namespace {

constexpr std::size_t kMaxWindowEntries = 4096;  // bounds the windows at any rate

int64_t WindowNs(double window_s) { return std::max<int64_t>(1, static_cast<int64_t>(window_s * 1e9)); }

// The median [s] of one figure [ns] of the window's round trips; 0 for none.
template <class Figure>
double MedianS(const std::deque<RoundTrip>& trips, Figure figure_ns) {
  if (trips.empty()) return 0.0;
  std::vector<int64_t> values;
  values.reserve(trips.size());
  for (const RoundTrip& t : trips) values.push_back(figure_ns(t));
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return static_cast<double>(*mid) * 1e-9;
}

}  // namespace

ClockOffsetEstimator::ClockOffsetEstimator(double window_s) : window_ns_(WindowNs(window_s)) {}

void ClockOffsetEstimator::Add(const RoundTrip& trip) {
  if (trip.RttNs() < 0) return;  // a vehicle stamp we cannot trust
  trips_.push_back(trip);
  while (trips_.size() > kMaxWindowEntries || trips_.front().t4_ns <= trip.t4_ns - window_ns_) {
    trips_.pop_front();
  }
}

double ClockOffsetEstimator::OffsetS() const {
  if (trips_.empty()) return 0.0;
  const auto quickest =
      std::min_element(trips_.begin(), trips_.end(),
                       [](const RoundTrip& a, const RoundTrip& b) { return a.RttNs() < b.RttNs(); });
  return static_cast<double>(quickest->OffsetNs()) * 1e-9;
}

double ClockOffsetEstimator::MedianRttS() const {
  return MedianS(trips_, [](const RoundTrip& t) { return t.RttNs(); });
}

double ClockOffsetEstimator::MinRttS() const {
  if (trips_.empty()) return 0.0;
  int64_t best = trips_.front().RttNs();
  for (const RoundTrip& t : trips_) best = std::min(best, t.RttNs());
  return static_cast<double>(best) * 1e-9;
}

double ClockOffsetEstimator::MedianStateLatencyS() const {
  if (trips_.empty()) return 0.0;
  return MedianS(trips_, [](const RoundTrip& t) { return t.t4_ns - t.t3_ns; }) + OffsetS();
}

SeqLossMeter::SeqLossMeter(double window_s) : window_ns_(WindowNs(window_s)) {}

void SeqLossMeter::Add(int64_t mono_ns, uint64_t seq) {
  if (!seqs_.empty() && seq <= seqs_.back().second) {
    seqs_.clear();  // the vehicle restarted (or a duplicate): start over
    stride_ = 0;
  }
  if (!seqs_.empty()) {
    const uint64_t step = seq - seqs_.back().second;
    stride_ = stride_ == 0 ? step : std::min(stride_, step);
  }
  seqs_.emplace_back(mono_ns, seq);
  if (seqs_.size() > kMaxWindowEntries) seqs_.pop_front();
}

double SeqLossMeter::LossShare(int64_t now_mono_ns) {
  while (!seqs_.empty() && seqs_.front().first <= now_mono_ns - window_ns_) seqs_.pop_front();
  if (seqs_.size() < 2 || stride_ == 0) return 0.0;
  const uint64_t expected = (seqs_.back().second - seqs_.front().second) / stride_ + 1;
  const double received = static_cast<double>(seqs_.size());
  return std::max(0.0, 1.0 - received / static_cast<double>(expected));
}

std::string FormatLinkSummary(const LinkSnapshot& link) {
  if (!link.ever_received) return "no state received";
  std::string out;
  if (link.clock_synced) {
    out = fmt::format("RTT {:.0f} ms (min {:.0f}), one-way {:.0f} ms (median), clock offset {:+.1f} ms",
                      link.rtt_s * 1e3, link.rtt_min_s * 1e3, link.latency_median_s * 1e3,
                      link.clock_offset_s * 1e3);
  } else {
    out = fmt::format(
        "no round trip yet (no command named by a state), latency {:.0f} ms with the clock offset",
        link.latency_s * 1e3);
  }
  out += fmt::format(", state loss {:.1f} % at {:.1f} Hz", link.state_loss * 1e2, link.state_rate_hz);
  if (link.newest_state_age_s >= 0.0)
    out += fmt::format(", newest state {:.0f} ms old", link.newest_state_age_s * 1e3);
  if (link.lost) out += ", LINK LOST";
  return out;
}

LinkMonitor::LinkMonitor(double lost_timeout_s, double rate_window_s, double stats_window_s)
    : timeout_ns_(static_cast<int64_t>(lost_timeout_s * 1e9)),
      rate_(rate_window_s),
      offset_(stats_window_s),
      loss_(stats_window_s) {}

void LinkMonitor::OnCommandSent(uint64_t seq, int64_t stamp_ns) {
  sent_[seq % sent_.size()] = {seq, stamp_ns};
}

LinkEvent LinkMonitor::OnState(int64_t receive_mono_ns, int64_t receive_wall_ns,
                               const StateLinkStamps& state) {
  rate_.Add(receive_mono_ns);
  loss_.Add(receive_mono_ns, state.seq);
  last_mono_ns_ = receive_mono_ns;
  last_stamp_ns_ = state.stamp_ns;
  const auto& sent = sent_[state.last_command_seq % sent_.size()];
  if (state.command_age_s >= 0.0 && state.last_command_seq != 0 && sent.first == state.last_command_seq) {
    const auto accepted_ns = state.stamp_ns - static_cast<int64_t>(state.command_age_s * 1e9);
    offset_.Add(RoundTrip{sent.second, accepted_ns, state.stamp_ns, receive_wall_ns});
  }
  latency_s_ = static_cast<double>(receive_wall_ns - state.stamp_ns) * 1e-9 + offset_.OffsetS();
  command_age_s_ = state.command_age_s;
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

LinkSnapshot LinkMonitor::Snapshot(int64_t now_mono_ns, int64_t now_wall_ns) {
  LinkSnapshot s;
  s.ever_received = last_mono_ns_.has_value();
  s.lost = lost_;
  s.state_rate_hz = rate_.RateHz(now_mono_ns);
  s.state_age_s = last_mono_ns_ ? static_cast<double>(now_mono_ns - *last_mono_ns_) * 1e-9 : -1.0;
  s.latency_s = latency_s_;
  s.latency_max_s = latency_max_s_;
  s.command_age_s = command_age_s_;
  s.clock_synced = offset_.valid();
  s.clock_offset_s = offset_.OffsetS();
  s.rtt_s = offset_.MedianRttS();
  s.rtt_min_s = offset_.MinRttS();
  s.latency_median_s = offset_.MedianStateLatencyS();
  if (last_mono_ns_ && now_wall_ns != 0) {
    s.newest_state_age_s = static_cast<double>(now_wall_ns - last_stamp_ns_) * 1e-9 + s.clock_offset_s;
  }
  s.state_loss = loss_.LossShare(now_mono_ns);
  s.state_stride = loss_.stride();
  s.states_received = rate_.total();
  s.lost_events = lost_events_;
  return s;
}

}  // namespace rover::op
