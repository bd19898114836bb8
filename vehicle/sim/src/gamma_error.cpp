#include "rover/sim/gamma_error.hpp"

#include <algorithm>
#include <cmath>

#include "rover/common/units.hpp"

namespace rover::sim {

void GammaErrorAccumulator::Add(double time_s, const std::array<double, 3>& truth_rad,
                                const std::array<double, 3>& estimate_rad,
                                const std::array<bool, 3>& in_contact) {
  ++summary_.updates;
  for (std::size_t j = 0; j < 3; ++j) {
    const double truth = truth_rad[j];
    if (!std::isfinite(truth) || !std::isfinite(time_s)) continue;
    // A jump counts whatever the contact state: it is the truth that is set-valued.
    if (has_last_[j] && std::abs(truth - last_truth_rad_[j]) > options_.jump_threshold_rad) {
      jump_time_s_[j] = time_s;
      jumped_[j] = true;
      ++summary_.jumps[j];
    }
    last_truth_rad_[j] = truth;
    has_last_[j] = true;
    if (!in_contact[j] || !std::isfinite(estimate_rad[j])) continue;
    if (jumped_[j] && time_s - jump_time_s_[j] < options_.exclusion_s) {
      ++summary_.excluded[j];
      continue;
    }
    const double e_deg = std::remainder(estimate_rad[j] - truth, 2.0 * kPi) / kDegToRad;
    sum_sq_deg2_[j] += e_deg * e_deg;
    summary_.max_abs_deg[j] = std::max(summary_.max_abs_deg[j], std::abs(e_deg));
    ++summary_.samples[j];
  }
}

GammaErrorSummary GammaErrorAccumulator::Summary() const {
  GammaErrorSummary out = summary_;
  for (std::size_t j = 0; j < 3; ++j) {
    out.rms_deg[j] =
        out.samples[j] > 0 ? std::sqrt(sum_sq_deg2_[j] / static_cast<double>(out.samples[j])) : 0.0;
  }
  return out;
}

}  // namespace rover::sim
