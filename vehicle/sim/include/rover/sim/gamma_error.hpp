#pragma once
// The contact-angle (gamma) error of a configuration estimate against the simulator's
// truth, scored as the closed-loop targets and the estimator's closed-loop test score
// it: per pod, the RMS of the wrapped error over the samples where the pod is in
// contact, except within `exclusion_s` after the pod's true gamma jumped by more than
// `jump_threshold_rad` between two consecutive samples (a wheel meeting a riser
// touches two faces at once: gamma is set-valued there). The same rules serve the
// vehicle (in process, every control cycle) and a reader of a recording (the
// rt/rover/sim/truth samples joined with rt/rover/state), so the two figures compare.
//
// Pure: no clock (the caller passes the simulator's time), no allocation.
#include <array>
#include <cstdint>

namespace rover::sim {

struct GammaErrorOptions {
  double jump_threshold_rad = 20.0 * 3.14159265358979323846 / 180.0;
  double exclusion_s = 0.1;
};

struct GammaErrorSummary {
  std::array<double, 3> rms_deg{};          ///< per pod (the caller's pod order); 0 without samples
  std::array<double, 3> max_abs_deg{};      ///< largest |error| among the scored samples
  std::array<std::uint64_t, 3> samples{};   ///< scored samples
  std::array<std::uint64_t, 3> excluded{};  ///< in contact but within exclusion_s after a jump
  std::array<std::uint64_t, 3> jumps{};     ///< truth jumps beyond the threshold
  std::uint64_t updates = 0;                ///< Add() calls
};

class GammaErrorAccumulator {
 public:
  explicit GammaErrorAccumulator(GammaErrorOptions options = {}) : options_(options) {}

  /// One sample: the simulator time [s], the true and estimated gamma [rad] and the
  /// contact flags of the three pods, in one pod order the caller keeps. A sample
  /// with a non-finite value is ignored for that pod (neither scored nor a jump).
  void Add(double time_s, const std::array<double, 3>& truth_rad, const std::array<double, 3>& estimate_rad,
           const std::array<bool, 3>& in_contact);

  [[nodiscard]] GammaErrorSummary Summary() const;
  [[nodiscard]] const GammaErrorOptions& options() const { return options_; }

 private:
  GammaErrorOptions options_;
  std::array<double, 3> sum_sq_deg2_{};
  GammaErrorSummary summary_;
  std::array<double, 3> last_truth_rad_{};
  std::array<bool, 3> has_last_{};
  std::array<double, 3> jump_time_s_{};
  std::array<bool, 3> jumped_{};
};

}  // namespace rover::sim
