#include "prediction_scorer.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "rover/common/units.hpp"
#include "rover/sim/gamma_error.hpp"

namespace rover::assist::testing {
namespace {

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

double RelativeError(double predicted, double computed) {
  if (std::isinf(predicted) && std::isinf(computed)) return 0.0;
  if (!(std::abs(computed) > 0.0)) return std::numeric_limits<double>::infinity();
  return std::abs(predicted - computed) / std::abs(computed);
}

}  // namespace

EstimateSample FromTruth(const sim::GroundTruth& t, double dt_s) {
  EstimateSample s;
  s.valid = true;
  s.dt_s = dt_s;
  const Eigen::Vector3d v_H = sim::VelocityOfOInLevelHeading(t);
  s.v_forward_mps = v_H.x();
  s.v_up_mps = v_H.z();
  s.yaw_rate_radps = t.w_WB_B.z();
  s.body_pitch_rad = t.pitch_rad;
  s.body_roll_rad = t.roll_rad;
  s.config = t.config;
  s.in_contact = t.in_contact;
  return s;
}

Pose2 PoseOf(const sim::GroundTruth& t) {
  return Pose2{t.X_WB.translation().x(), t.X_WB.translation().y(), t.yaw_rad};
}

double TrueForceAngle(const model::Geometry& g, const sim::GroundTruth& t) {
  const double gamma[3] = {t.config.gamma0_rad, t.config.front.gamma_rad, t.config.rear.gamma_rad};
  std::array<Eigen::Matrix3d, 3> R_WK{};
  for (std::size_t j = 0; j < 3; ++j)
    R_WK[j] = t.R_WP[j] * Eigen::AngleAxisd(gamma[j], Eigen::Vector3d::UnitY()).toRotationMatrix();
  const ForceAngleResult fa = RoverForceAngle(g, t.p_WC, R_WK);
  return fa.valid ? fa.measure : 0.0;
}

double Score::MinLeadS() const {
  double m = std::numeric_limits<double>::infinity();
  for (const Contact& c : contacts) m = std::min(m, c.lead_s);
  return m;
}

double Score::WorstMarginError() const {
  double w = 0.0;
  for (const Contact& c : contacts) w = std::max(w, RelativeError(c.predicted_margin, c.computed_margin));
  return w;
}

double Score::WorstContactGammaErrorDeg() const {
  double w = 0.0;
  for (const Contact& c : contacts) w = std::max(w, std::abs(c.predicted_gamma_deg - c.true_gamma_deg));
  return w;
}

std::string Score::Describe() const {
  std::string out;
  char line[256];
  for (const Contact& c : contacts) {
    std::snprintf(line, sizeof line,
                  "  %s pod meets a %.2f m riser at t %.2f s (x %.2f m): announced %.2f s before, margin "
                  "predicted %.3f, at contact %.3f; gamma at contact predicted %.1f, true %.1f deg\n",
                  c.pod == 0 ? "central" : "rear", c.final_height_m, c.time_s, c.x_m, c.lead_s,
                  c.predicted_margin, c.computed_margin, c.predicted_gamma_deg, c.true_gamma_deg);
    out += line;
  }
  std::snprintf(line, sizeof line,
                "  tip-over: first warning at %.2f s (the truth below the threshold at %.2f s), least true "
                "stability %.3f "
                "at %.2f s, least predicted %.3f\n",
                first_warning_s, first_true_below_warn_s, worst_true_stability, worst_true_stability_s,
                min_predicted_stability);
  out += line;
  std::snprintf(line, sizeof line,
                "  %d pod angles compared: gamma p95 %.2f deg (max %.1f), alpha p95 %.2f deg\n", compared,
                gamma_p95_deg, gamma_max_deg, alpha_p95_deg);
  out += line;
  return out;
}

PredictionScorer::PredictionScorer(const model::Geometry& geometry, double stability_warn)
    : g_(geometry), stability_warn_(stability_warn) {}

void PredictionScorer::OnPrediction(const sim::GroundTruth& t, const Prediction& p) {
  if (!p.valid) return;
  if (tip_.first_warning_s < 0.0 && p.min_stability < stability_warn_) tip_.first_warning_s = t.time_s;
  tip_.min_predicted_stability = std::min(tip_.min_predicted_stability, p.min_stability);
  Stored s;
  s.time_s = t.time_s;
  s.s0_m = t.path_s_m[0];
  s.n = p.n_samples;
  s.samples = p.samples;
  stored_.push_back(s);
  for (std::size_t i = 0; i < p.n_risers; ++i) {
    const RiserAhead& r = p.risers[i];
    if (r.height_m <= 0.0) continue;
    auto it = std::find_if(announced_.begin(), announced_.end(), [&](const Announced& a) {
      return a.pod == r.pod && std::abs(a.x_m - r.x_m) < 0.1;
    });
    if (it == announced_.end()) {
      announced_.push_back(Announced{r.pod, r.x_m, t.time_s, {}});
      it = announced_.end() - 1;
    }
    it->history.push_back({t.time_s, r.climb.margin, r.height_m, r.gamma_at_contact_rad * kRadToDeg});
  }
}

void PredictionScorer::Compare(const sim::GroundTruth& t) {
  for (const Stored& s : stored_) {
    const double travelled = t.path_s_m[0] - s.s0_m;
    const double k = std::round(travelled / 0.05);
    if (k < 1.0 || k >= static_cast<double>(s.n) || std::abs(travelled - 0.05 * k) > 0.0015) continue;
    const PredictedSample& p = s.samples[static_cast<std::size_t>(k)];
    if (!p.placed) continue;
    const double g_true[3] = {t.config.gamma0_rad, t.config.front.gamma_rad, t.config.rear.gamma_rad};
    const double g_pred[3] = {p.config.gamma0_rad, p.config.front.gamma_rad, p.config.rear.gamma_rad};
    for (const std::size_t j : {std::size_t{0}, std::size_t{2}}) {
      if (!p.known[j] || !t.in_contact[j]) continue;
      const double pod = static_cast<double>(j);
      gamma_err_.push_back({t.time_s, pod, std::abs(g_pred[j] - g_true[j]) * kRadToDeg});
      if (j == 2)
        alpha_err_.push_back(
            {t.time_s, pod, std::abs(p.config.rear.alpha_rad - t.config.rear.alpha_rad) * kRadToDeg});
    }
  }
}

void PredictionScorer::OnTruth(const sim::GroundTruth& t, const TerrainMemory& memory,
                               const Predictor& predictor) {
  if (!started_) {
    started_ = true;
    x_start_m_ = t.X_WB.translation().x();
    last_gamma_ = {t.config.gamma0_rad, t.config.front.gamma_rad, t.config.rear.gamma_rad};
    flat_measure_ = TrueForceAngle(g_, t);
  }
  const double stability = flat_measure_ > 0.0 ? TrueForceAngle(g_, t) / flat_measure_ : 0.0;
  if (tip_.first_true_below_warn_s < 0.0 && stability < stability_warn_)
    tip_.first_true_below_warn_s = t.time_s;
  if (stability < tip_.worst_true_stability) {
    tip_.worst_true_stability = stability;
    tip_.worst_true_stability_s = t.time_s;
  }
  const std::array<double, 3> g{t.config.gamma0_rad, t.config.front.gamma_rad, t.config.rear.gamma_rad};
  for (const int pod : {0, 2}) {
    const auto j = static_cast<std::size_t>(pod);
    // A wheel meeting a face, as the gamma scorer has it.
    const bool jump = std::abs(g[j] - last_gamma_[j]) > sim::GammaErrorOptions{}.jump_threshold_rad;
    if (jump) {
      jump_s_[j] = t.time_s;
      jumps_.push_back({t.time_s, static_cast<double>(pod)});
    }
    // A riser: the contact angle jumps toward the face (nose-down angles: negative).
    if (!jump || g[j] > last_gamma_[j]) continue;
    Contact c;
    c.pod = pod;
    c.time_s = t.time_s;
    c.x_m = t.p_WC[j].x() - x_start_m_;
    c.true_gamma_deg = g[j] * kRadToDeg;
    for (const Announced& a : announced_) {
      if (a.pod != pod || std::abs(a.x_m - c.x_m) > 0.1 || a.first_s > c.time_s) continue;
      c.lead_s = c.time_s - a.first_s;
      for (const auto& h : a.history) {
        c.final_height_m = h[2];
        c.predicted_gamma_deg = h[3];
        if (h[0] <= c.time_s - 1.0) {
          c.predicted_margin = h[1];
          c.height_m = h[2];
        }
      }
      // What the vehicle computes when the pod gets there: eq. 11 on its estimate.
      const EstimateSample& e = memory.latest();
      const SagittalPose pose =
          PoseFromPitches(g_, e.body_pitch_rad, e.body_pitch_rad + e.config.front.alpha_rad,
                          e.body_pitch_rad + e.config.rear.alpha_rad);
      c.computed_margin = predictor.ClimbAt(pose, pod, c.final_height_m).margin;
    }
    contacts_.push_back(c);
  }
  last_gamma_ = g;
  Compare(t);
}

Score PredictionScorer::Finish() const {
  const auto kept = [&](const std::vector<std::array<double, 3>>& errs) {
    std::vector<double> out;
    for (const auto& e : errs) {
      const bool near_jump =
          std::any_of(jumps_.begin(), jumps_.end(), [&](const std::array<double, 2>& jump) {
            return jump[1] == e[1] && std::abs(jump[0] - e[0]) < 0.1;
          });
      if (!near_jump) out.push_back(e[2]);
    }
    return out;
  };
  const std::vector<double> gamma = kept(gamma_err_);
  Score s = tip_;
  s.contacts = contacts_;
  s.compared = static_cast<int>(gamma.size());
  s.gamma_p95_deg = Quantile(gamma, 0.95);
  s.gamma_max_deg = gamma.empty() ? 0.0 : *std::max_element(gamma.begin(), gamma.end());
  s.alpha_p95_deg = Quantile(kept(alpha_err_), 0.95);
  return s;
}

}  // namespace rover::assist::testing
