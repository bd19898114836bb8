#include "rover/dashboard/dashboard_input.hpp"

#include "rover/common/status.hpp"

#include <algorithm>

namespace rover::dashboard {

std::string_view ModeName(Mode mode) {
  switch (mode) {
    case Mode::kNoState: return "NO DATA";
    case Mode::kStarting: return "STARTING";
    case Mode::kDriving: return "DRIVING";
    case Mode::kStopped: return "STOPPED";
    case Mode::kStoppedNoCommand: return "STOPPED_NO_COMMAND";
    case Mode::kEstop: return "ESTOP";
    case Mode::kDegraded: return "DEGRADED";
  }
  return "NO DATA";
}

History::History(std::size_t capacity) : buffer_(std::max<std::size_t>(capacity, 1)) {}

void History::Push(const HistorySample& sample) {
  if (size_ < buffer_.size()) {
    buffer_[(head_ + size_) % buffer_.size()] = sample;
    ++size_;
  } else {
    buffer_[head_] = sample;  // overwrite the oldest
    head_ = (head_ + 1) % buffer_.size();
  }
}

void History::Clear() {
  head_ = 0;
  size_ = 0;
}

const HistorySample& History::operator[](std::size_t i) const {
  ROVER_CHECK(i < size_, "History: index past the newest sample");
  return buffer_[(head_ + i) % buffer_.size()];
}

}  // namespace rover::dashboard
