#include "rover/input/mission.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <system_error>

namespace rover::input {
namespace {

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

std::vector<std::string_view> SplitWords(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && IsSpace(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !IsSpace(line[i])) ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

/// Printable excerpt of user text for an error message (no control bytes, bounded).
std::string Quote(std::string_view s) {
  std::string out = "'";
  const std::size_t n = std::min<std::size_t>(s.size(), 32);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c >= 0x20 && c < 0x7f) {
      out.push_back(static_cast<char>(c));
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned>(c));
      out += buf;
    }
  }
  if (s.size() > n) out += "...";
  out += "'";
  return out;
}

/// A whole-word decimal number (from_chars: locale-independent, never throws).
bool ParseNumber(std::string_view s, double& out) {
  if (s.empty()) return false;
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (*first == '+') ++first;  // from_chars rejects a leading '+', people write it
  if (first == last) return false;
  const auto [ptr, ec] = std::from_chars(first, last, out);
  return ec == std::errc() && ptr == last;
}

/// The leading duration of a segment line [s].
Result<double> ParseDuration(std::string_view word, const MissionParseOptions& options) {
  double duration = 0.0;
  if (!ParseNumber(word, duration)) {
    return Status(StatusCode::kParseError, "expected a duration in seconds first, got " + Quote(word));
  }
  if (!std::isfinite(duration) || duration < 0.0) {
    return Status(StatusCode::kParseError, "duration must be a finite number >= 0, got " + Quote(word));
  }
  if (duration > options.max_duration_s) {
    return Status(StatusCode::kParseError, "duration " + Quote(word) + " exceeds the limit of " +
                                               std::to_string(options.max_duration_s) + " s");
  }
  return duration;
}

/// The key=value words after a drive segment's duration (keys vx vy vz wx wy wz,
/// each at most once, within the options' limits) into *twist.
Status ParseTwistWords(const std::vector<std::string_view>& words, const MissionParseOptions& options,
                       model::Twist* twist) {
  static constexpr std::string_view kKeys[6] = {"vx", "vy", "vz", "wx", "wy", "wz"};
  double* const slots[6] = {&(*twist)[model::kVx], &(*twist)[model::kVy], &(*twist)[model::kVz],
                            &(*twist)[model::kWx], &(*twist)[model::kWy], &(*twist)[model::kWz]};
  bool seen[6] = {false, false, false, false, false, false};
  for (std::size_t w = 1; w < words.size(); ++w) {
    const std::string_view word = words[w];
    const std::size_t eq = word.find('=');
    if (eq == std::string_view::npos) {
      return Status(
          StatusCode::kParseError,
          "expected key=value (keys vx vy vz wx wy wz) or hold/estop/clear_estop, got " + Quote(word));
    }
    const std::string_view key = word.substr(0, eq);
    const std::string_view value_text = word.substr(eq + 1);
    int index = -1;
    for (int k = 0; k < 6; ++k) {
      if (key == kKeys[k]) index = k;
    }
    if (index < 0) {
      return Status(StatusCode::kParseError, "unknown key " + Quote(key) + " (expected vx vy vz wx wy wz)");
    }
    const auto slot = static_cast<std::size_t>(index);
    if (seen[slot]) return Status(StatusCode::kParseError, "key " + Quote(key) + " given twice");
    seen[slot] = true;
    double value = 0.0;
    if (!ParseNumber(value_text, value) || !std::isfinite(value)) {
      return Status(StatusCode::kParseError,
                    "value of " + std::string(key) + " must be a finite number, got " + Quote(value_text));
    }
    const bool linear = index < 3;
    const double limit = linear ? options.max_abs_linear_mps : options.max_abs_angular_radps;
    if (std::abs(value) > limit) {
      return Status(StatusCode::kParseError, std::string(key) + "=" + std::string(value_text) +
                                                 " exceeds the limit of " + std::to_string(limit) +
                                                 (linear ? " m/s" : " rad/s"));
    }
    *slots[slot] = value;
  }
  return Status::Ok();
}

/// One non-empty line: "<duration> hold|estop|clear_estop" or "<duration> key=value...".
Result<MissionSegment> ParseSegment(const std::vector<std::string_view>& words,
                                    const MissionParseOptions& options) {
  MissionSegment segment;
  ROVER_ASSIGN_OR_RETURN(segment.duration_s, ParseDuration(words[0], options));
  if (words.size() >= 2 && (words[1] == "hold" || words[1] == "estop" || words[1] == "clear_estop")) {
    segment.kind = words[1] == "hold"    ? SegmentKind::kHold
                   : words[1] == "estop" ? SegmentKind::kEstop
                                         : SegmentKind::kClearEstop;
    if (words.size() > 2) {
      return Status(StatusCode::kParseError,
                    "unexpected " + Quote(words[2]) + " after '" + std::string(words[1]) + "'");
    }
    return segment;
  }
  segment.kind = SegmentKind::kDrive;
  ROVER_RETURN_IF_ERROR(ParseTwistWords(words, options, &segment.twist));
  return segment;
}

}  // namespace

double Mission::TotalDurationS() const {
  double total = 0.0;
  for (const auto& segment : segments) total += segment.duration_s;
  return total;
}

Result<Mission> ParseMission(std::string_view text, const MissionParseOptions& options) {
  Mission mission;
  // Every bad line, one per line of text ("line 3: ..."; no prefix for line 0).
  std::string errors;
  std::size_t error_count = 0;
  auto fail = [&](int line, const std::string& message) {
    if (error_count >= options.max_errors) return;
    if (error_count > 0) errors += '\n';
    ++error_count;
    if (line > 0) errors += "line " + std::to_string(line) + ": ";
    errors += message;
  };

  int line_number = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos) {
      line = line.substr(0, hash);
    }
    const auto words = SplitWords(line);
    if (!words.empty()) {
      auto segment = ParseSegment(words, options);
      if (segment.ok()) {
        segment.value().source_line = line_number;
        mission.segments.push_back(segment.value());
      } else {
        fail(line_number, segment.status().message());
      }
    }
    if (end == text.size()) break;
  }

  if (error_count == 0 && mission.segments.empty()) {
    fail(0, "mission has no segments");
  }
  if (error_count == 0 && mission.TotalDurationS() <= 0.0) {
    // Only zero-length segments: it would end before the first command went out.
    fail(0, "mission has zero total duration");
  }
  if (error_count > 0) return Status(StatusCode::kParseError, std::move(errors));
  return Result<Mission>(std::move(mission));
}

MissionPlayer::MissionPlayer(Mission mission) : mission_(std::move(mission)) {
  start_s_.reserve(mission_.segments.size());
  for (const auto& segment : mission_.segments) {
    start_s_.push_back(total_s_);
    total_s_ += segment.duration_s;
  }
}

MissionOutput MissionPlayer::At(double elapsed_s) const {
  MissionOutput out;
  if (!std::isfinite(elapsed_s) || elapsed_s < 0.0) return out;  // not started: disabled zero
  if (elapsed_s >= total_s_) {
    out.finished = true;
    return out;
  }
  // Last segment starting at or before elapsed_s with a non-zero length.
  const auto it = std::upper_bound(start_s_.begin(), start_s_.end(), elapsed_s);
  std::size_t i = static_cast<std::size_t>(it - start_s_.begin()) - 1;
  while (i > 0 && mission_.segments[i].duration_s <= 0.0) --i;
  const MissionSegment& segment = mission_.segments[i];
  out.segment_index = i;
  if (segment.kind == SegmentKind::kDrive) {
    out.command.enable = true;
    out.command.twist = segment.twist;
  }
  return out;
}

MissionOutput MissionPlayer::Update(double elapsed_s) {
  MissionOutput out = At(elapsed_s);
  if (!std::isfinite(elapsed_s) || elapsed_s < last_update_s_) return out;
  last_update_s_ = elapsed_s;
  while (next_event_ < start_s_.size() && start_s_[next_event_] <= elapsed_s) {
    const SegmentKind kind = mission_.segments[next_event_].kind;
    if (kind == SegmentKind::kEstop) out.estop_actions.push_back(EstopAction::kEngage);
    if (kind == SegmentKind::kClearEstop) out.estop_actions.push_back(EstopAction::kClear);
    ++next_event_;
  }
  return out;
}

}  // namespace rover::input
