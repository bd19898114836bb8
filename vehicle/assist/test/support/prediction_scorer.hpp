#pragma once
// Scores the predictor against the simulator's truth (docs/ASSIST.md "How it is
// measured"): each prediction's samples against the configuration the rover really took
// when its central axle had travelled that far; each riser contact of the central and
// rear pods (a jump of that pod's true contact angle toward a face) against the
// announcements before it; the climb margin predicted at contact against the one the
// vehicle computes from its estimate when the pod gets there. The truth only scores.
#include <array>
#include <string>
#include <vector>

#include "rover/assist/predictor.hpp"
#include "rover/assist/terrain_memory.hpp"
#include "rover/sim/simulator.hpp"

namespace rover::assist::testing {

/// The memory's sample for a truth (the predictor's tests that leave the estimator out).
EstimateSample FromTruth(const sim::GroundTruth& t, double dt_s);
/// The truth's pose in the odometry plane.
Pose2 PoseOf(const sim::GroundTruth& t);
/// The force-angle measure of the true configuration (the six wheels' contacts below
/// their true wheel centres, each pod's mass at its true axle), not normalised [N m].
double TrueForceAngle(const model::Geometry& g, const sim::GroundTruth& t);

struct Contact {
  int pod = 0;
  double time_s = 0.0;
  double x_m = 0.0;                  ///< the axle at contact, from the start, along the course
  double lead_s = -1.0;              ///< contact time minus the first announcement (< 0: none)
  double predicted_margin = 0.0;     ///< by the latest prediction >= 1 s before contact
  double computed_margin = 0.0;      ///< from the estimate at contact
  double height_m = 0.0;             ///< as that prediction had it (the front pod may be on it)
  double final_height_m = 0.0;       ///< as the last prediction before contact had it
  double predicted_gamma_deg = 0.0;  ///< at contact, by the last prediction before it
  double true_gamma_deg = 0.0;       ///< the pod's true contact angle once it touched
};

struct Score {
  std::vector<Contact> contacts;
  int compared = 0;  ///< predicted pod angles compared with the truth
  double gamma_p95_deg = 0.0;
  double gamma_max_deg = 0.0;
  double alpha_p95_deg = 0.0;
  [[nodiscard]] double MinLeadS() const;
  [[nodiscard]] double WorstMarginError() const;  ///< relative, over the contacts
  [[nodiscard]] double WorstContactGammaErrorDeg() const;
  [[nodiscard]] std::string Describe() const;
  /// Tip-over: the first prediction whose least stability was below `stability_warn`,
  /// the least true stability (over its flat-ground value) and when.
  double first_warning_s = -1.0;
  double worst_true_stability = 1.0;
  double worst_true_stability_s = 0.0;
  double first_true_below_warn_s = -1.0;  ///< when the true stability first fell below it
  double min_predicted_stability = 1.0;
};

class PredictionScorer {
 public:
  explicit PredictionScorer(const model::Geometry& geometry, double stability_warn = 0.5);
  /// A prediction made at truth t.
  void OnPrediction(const sim::GroundTruth& t, const Prediction& p);
  /// Every step after the memory took its estimate.
  void OnTruth(const sim::GroundTruth& t, const TerrainMemory& memory, const Predictor& predictor);
  [[nodiscard]] Score Finish() const;

 private:
  struct Stored {
    double time_s = 0.0;
    double s0_m = 0.0;  ///< the central axle's true arc length then
    std::array<PredictedSample, kMaxSamples> samples{};
    std::size_t n = 0;
  };
  struct Announced {
    int pod = 0;
    double x_m = 0.0;
    double first_s = 0.0;
    std::vector<std::array<double, 4>> history;  ///< (time, margin, height, gamma) per prediction
  };
  void Compare(const sim::GroundTruth& t);

  model::Geometry g_;
  double stability_warn_;
  double flat_measure_ = 0.0;  ///< TrueForceAngle at the start (flat ground, at rest)
  Score tip_;                  ///< the tip-over fields of the score
  bool started_ = false;
  double x_start_m_ = 0.0;
  std::vector<Stored> stored_;
  std::vector<Announced> announced_;
  std::vector<Contact> contacts_;
  std::array<double, 3> last_gamma_{};
  std::array<double, 3> jump_s_{-1.0, -1.0, -1.0};
  // (time, pod, error [deg]) of each comparison, and the true contact-angle jumps:
  // comparisons within 0.1 s of a jump of that pod are left out (a wheel meeting a face
  // touches two at once: gamma is set-valued there, and 3 cm of distance decide it).
  std::vector<std::array<double, 3>> gamma_err_;
  std::vector<std::array<double, 3>> alpha_err_;
  std::vector<std::array<double, 2>> jumps_;
};

}  // namespace rover::assist::testing
