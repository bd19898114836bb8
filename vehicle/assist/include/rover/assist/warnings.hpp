#pragma once
// The warning line of a prediction (docs/ASSIST.md "Warnings"): the most urgent of the
// risers ahead of the central and rear pods and the least tip-over stability ahead, as
// one line of text with a level, and whether it names an event the tracker has not
// seen before (so that the vehicle logs each event once). Pure, no allocation.
#include <array>
#include <cstddef>

#include "rover/assist/predictor.hpp"

namespace rover::assist {

/// Every riser ahead is announced (kWarn); one whose predicted climb margin is below 1
/// (eq. 11 says the pod cannot climb it) is critical.
struct WarningOptions {
  /// Stability (the force-angle measure over its flat-ground value) below these warns /
  /// is critical.
  double stability_warn = 0.5;
  double stability_critical = 0.25;
};

enum class WarningLevel : int { kNone = 0, kWarn = 1, kCritical = 2 };

struct Warning {
  WarningLevel level = WarningLevel::kNone;
  std::array<char, 160> text{};  ///< "" with kNone
  bool new_event = false;        ///< an event not named by an earlier Update
};

class WarningTracker {
 public:
  explicit WarningTracker(WarningOptions options = {}) : options_(options) {}
  /// The line for this prediction (kNone for an invalid one).
  const Warning& Update(const Prediction& p);
  [[nodiscard]] const Warning& warning() const { return out_; }
  [[nodiscard]] const WarningOptions& options() const { return options_; }

 private:
  struct Event {
    int kind = -1;     ///< pod (0, 2) of a riser, 3 for stability
    double x_m = 0.0;  ///< where (the riser's foot in the memory; unused for stability)
    /// A riser first announced, then found one the pod cannot climb, is logged twice.
    WarningLevel level = WarningLevel::kNone;
  };
  [[nodiscard]] bool Seen(const Event& e) const;
  void Remember(const Event& e);

  WarningOptions options_;
  Warning out_;
  std::array<Event, 16> seen_{};
  std::size_t next_ = 0;
  bool stability_active_ = false;
};

}  // namespace rover::assist
