#pragma once
// The terrain memory (docs/ASSIST.md "Terrain memory"): the path the leading pod's axle
// midpoint traced, in the vehicle's own odometry, built from the estimate only (never
// the course or the simulator). The wheel-centre path is what the pods that follow
// ride on: each of their axles will pass along it, so the predictor places the rover
// on it directly (no ground profile, no wheel-radius dilation to undo).
//
// The odometry is sagittal and unrolled along the track, as the estimator's terrain
// trace: x the distance O travelled forward in its level heading frame, z up. Points
// are kept while the rover drives forward, every kSpacingM of the axle's motion, in a
// ring of kCapacity (10 m at 1 cm); each keeps the world roll of the pod that traced it
// and the heading it was traced at. Ahead of the front axle nothing is known.
//
// Pure: no DDS, no clock (dt comes with each estimate), no allocation after
// construction.
#include <Eigen/Core>

#include <array>
#include <cstddef>

#include "rover/model/geometry.hpp"

namespace rover::assist {

/// One estimate as the memory takes it (the vehicle's ConfigurationEstimate and its
/// body gyro, in the vehicle core's adapter).
struct EstimateSample {
  double dt_s = 0.0;  ///< since the previous sample
  bool valid = false;
  double v_forward_mps = 0.0;  ///< O in the level heading frame (forward, up)
  double v_up_mps = 0.0;
  double yaw_rate_radps = 0.0;
  double body_pitch_rad = 0.0;  ///< + nose down
  double body_roll_rad = 0.0;
  model::Configuration config;                       ///< alpha, beta, gamma per end pod
  std::array<bool, 3> in_contact{true, true, true};  ///< [central, front, rear]
};

struct TerrainPoint {
  double x_m = 0.0;          ///< along the track [m]
  double z_m = 0.0;          ///< up [m]
  double roll_rad = 0.0;     ///< world roll of the pod that traced it
  double heading_rad = 0.0;  ///< heading it was traced at
  double travelled_m = 0.0;  ///< the odometry's distance when it was traced
};

struct TerrainMemoryOptions {
  /// Height uncertainty of a point (1 sigma): at the time it is traced, and growing with
  /// the distance driven since (the odometry's vertical drift) [m, m per m].
  double sigma_base_m = 0.01;
  double sigma_per_m = 0.02;
};

/// The sagittal positions (x forward along the track, z up) of the axle midpoints and
/// the pivots from O for one estimate: what the memory traces and the predictor places.
struct SagittalPose {
  std::array<Eigen::Vector2d, 3> axle_m;   ///< C_j from O [central, front, rear]
  std::array<Eigen::Vector2d, 3> pivot_m;  ///< J_j from O (the central pod: O)
};
/// From the body pitch and the end pods' world pitches (theta + alpha_j).
[[nodiscard]] SagittalPose PoseFromPitches(const model::Geometry& g, double body_pitch_rad,
                                           double front_pitch_rad, double rear_pitch_rad);

class TerrainMemory {
 public:
  static constexpr std::size_t kCapacity = 1024;
  static constexpr double kSpacingM = 0.01;

  explicit TerrainMemory(const model::Geometry& geometry, TerrainMemoryOptions options = {});

  /// Integrates the odometry and traces the leading (front) axle while the rover moves
  /// forward. An invalid sample changes nothing; the first valid one seeds the path
  /// under the three axles.
  void Update(const EstimateSample& s);
  void Reset();

  [[nodiscard]] bool seeded() const { return count_ > 0; }
  [[nodiscard]] std::size_t size() const { return count_; }
  /// Point i, oldest first (i < size()).
  [[nodiscard]] const TerrainPoint& point(std::size_t i) const { return ring_[(head_ + i) % kCapacity]; }
  /// The point's height uncertainty now [m].
  [[nodiscard]] double SigmaM(std::size_t i) const;

  /// O in the odometry (x along the track, z up) and the heading [rad].
  [[nodiscard]] const Eigen::Vector2d& origin_m() const { return p_O_; }
  [[nodiscard]] double heading_rad() const { return heading_rad_; }
  [[nodiscard]] double travelled_m() const { return travelled_m_; }
  /// The latest valid estimate (the pose the predictor starts from).
  [[nodiscard]] const EstimateSample& latest() const { return latest_; }
  [[nodiscard]] const model::Geometry& geometry() const { return g_; }

 private:
  void Append(const Eigen::Vector2d& p, double roll_rad);

  model::Geometry g_;
  TerrainMemoryOptions options_;
  std::array<TerrainPoint, kCapacity> ring_{};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  Eigen::Vector2d p_O_ = Eigen::Vector2d::Zero();
  double heading_rad_ = 0.0;
  double travelled_m_ = 0.0;
  EstimateSample latest_;
};

}  // namespace rover::assist
