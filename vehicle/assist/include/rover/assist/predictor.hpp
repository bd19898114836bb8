#pragma once
// The margin predictor (docs/ASSIST.md "The predictor"): for the current command, the
// configurations the rover will take over the next horizon_m of travel, sampled every
// step_m, on the path the terrain memory holds, with the kineto-static margins of each
// (sigma, sigma_c, the climb margin of a pod meeting a riser, the force-angle tip-over
// stability, the wheel-rate demand and its saturation); the risers the central and rear
// pods will meet; the command's body path and where the rover will be after the link's
// round trip.
//
// How a sample is placed: the central axle advances distance d along the path; the
// body keeps its current pitch (the command holds the pitch rate at zero: the body
// pitch about the central axle is the mechanism's free direction); each end pod's axle
// is where the circle of its pod length about its pivot meets the path, nearest to
// where it would be had it advanced d too. Contact angles follow from the path's
// direction under each axle, rolls from the roll the front pod traced there. Beyond the
// memory's front end the path continues straight in its last direction, and the sample
// says which pods stand on that unknown ground.
//
// Pure: no DDS, no clock, no allocation per Predict (fixed arrays).
#include <Eigen/Core>

#include <array>
#include <cstddef>

#include "rover/assist/stability.hpp"
#include "rover/assist/terrain_memory.hpp"
#include "rover/model/model.hpp"

namespace rover::assist {

inline constexpr std::size_t kMaxSamples = 31;  ///< 1.5 m every 5 cm, both ends
inline constexpr std::size_t kMaxRisers = 6;
inline constexpr std::size_t kPathPoses = 21;  ///< 2 s every 0.1 s
/// Climb margins read at most this: an axle (almost) above its pivot needs (almost) no
/// push, and beyond 10 the wheels' friction cannot tell margins apart.
inline constexpr double kMaxClimbMargin = 10.0;
/// Two risers (of two pods, or of two predictions) whose feet lie this close along the
/// memory's x are the same riser [m]: the feet of a path's risers are far further apart.
inline constexpr double kSameRiserM = 0.1;

struct PredictorOptions {
  double horizon_m = 1.5;
  double step_m = 0.05;
  /// The command's path: this long, at kPathPoses poses.
  double path_horizon_s = 2.0;
  /// A stretch of the path steeper than this is a riser (up) or a drop (down).
  double riser_elevation_rad = 0.70;  // 40 deg
  /// ... once it rises or falls at least this much.
  double riser_min_height_m = 0.05;
  /// Below this commanded speed times are not given (the rover is not going there).
  double min_speed_mps = 0.02;
  /// Memory traced at a heading further than this from today's is not on the path.
  double heading_tolerance_rad = 0.35;  // 20 deg
};

/// A pose in the odometry's plane.
struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

struct PredictedSample {
  double distance_m = 0.0;           ///< the central axle's travel along the path from now
  double time_s = 0.0;               ///< at the commanded speed (infinite while standing)
  bool placed = false;               ///< a configuration reaches the path (false: out of reach)
  std::array<bool, 3> known{};       ///< [central, front, rear] on traced ground
  std::array<bool, 3> pod_placed{};  ///< [central, front, rear] reached the path
  model::Configuration config;
  double body_pitch_rad = 0.0;
  double body_roll_rad = 0.0;
  std::array<Eigen::Vector2d, 3> axle_m{};  ///< in the memory's odometry (x, z)
  double sigma = 0.0;
  double sigma_c = 0.0;
  /// Force-angle measure over its value on flat ground (1 as stable as on flat ground, 0
  /// tipping) and the tilt left before tipping [rad].
  double stability = 0.0;
  double tip_angle_rad = 0.0;
  double wheel_demand_radps = 0.0;  ///< the largest of the six rates the command needs
  bool saturates = false;           ///< beyond the wheel rate limit
};

/// A riser (height > 0) or a drop (< 0) ahead of the central or rear pod.
struct RiserAhead {
  int pod = model::kCentralPod;
  double height_m = 0.0;    ///< of the path, as far as the memory has traced it
  bool complete = true;     ///< false: the front pod is still on it (height so far)
  double x_m = 0.0;         ///< where the pod's axle meets it (memory odometry)
  double distance_m = 0.0;  ///< of the pod's axle to it, along the path
  double time_s = 0.0;      ///< at the commanded speed (infinite while standing)
  model::ClimbCheck climb;  ///< eq. 11 in the configuration predicted at contact
  /// The pod's contact angle once its wheel touches the riser (the path's direction
  /// just past the foot, in the pod's predicted pitch) [rad].
  double gamma_at_contact_rad = 0.0;
  bool placed = false;  ///< the contact configuration was found
  /// Every pod of the contact configuration stands on traced ground: only then do the
  /// margin and the contact angle say something (while the front pod is still on the
  /// riser, or beyond the traced path, they do not).
  bool known_at_contact = false;
  model::Configuration config_at_contact;
};

struct Prediction {
  bool valid = false;
  const char* reason = "no terrain memory yet";  ///< while not valid
  std::size_t n_samples = 0;
  std::array<PredictedSample, kMaxSamples> samples{};
  std::size_t n_risers = 0;
  std::array<RiserAhead, kMaxRisers> risers{};
  /// The command's path from the current odometry pose, every path_horizon_s / 20.
  std::array<Pose2, kPathPoses> path{};
  double round_trip_s = 0.0;
  Pose2 after_round_trip;
  /// The least stability over the placed samples and its distance.
  double min_stability = 1.0;
  double min_stability_distance_m = 0.0;
  /// How far ahead the memory knows the path under the central axle [m].
  double known_ahead_m = 0.0;
};

class Predictor {
 public:
  explicit Predictor(const model::Geometry& geometry, PredictorOptions options = {});

  /// The prediction for the command (forward speed [m/s], yaw rate [rad/s]: the limited
  /// command the vehicle drives) from the memory's latest estimate; pose: the body's
  /// odometry pose now; round_trip_s: the link's (0 without one).
  const Prediction& Predict(const TerrainMemory& memory, double vx_mps, double wz_radps, const Pose2& pose,
                            double round_trip_s);

  [[nodiscard]] const Prediction& prediction() const { return out_; }
  [[nodiscard]] const PredictorOptions& options() const { return options_; }

  /// Eq. 11 for pod j in the configuration of `pose` (from O, the memory's frame) at a
  /// riser of height_m: what the vehicle computes at a riser and the predictor at
  /// contact (the margin capped at kMaxClimbMargin).
  [[nodiscard]] model::ClimbCheck ClimbAt(const SagittalPose& pose, int pod, double height_m) const;

 private:
  struct Path;  // the memory's path as a polyline by arc length (src/predictor.cpp)

  void BuildPath(const TerrainMemory& memory);
  [[nodiscard]] bool Place(double d, PredictedSample* s, std::array<double, 3>* arc_hint) const;
  void Score(double vx_mps, double wz_radps, PredictedSample* s) const;
  void FindRisers(double speed_mps);
  void PathOfCommand(double vx_mps, double wz_radps, const Pose2& pose, double round_trip_s);

  model::Geometry g_;
  PredictorOptions options_;
  double flat_measure_ = 1.0;  ///< the force-angle measure on flat ground
  // The path: points and their arc lengths, oldest first (fixed capacity).
  std::array<Eigen::Vector2d, TerrainMemory::kCapacity> p_{};
  std::array<double, TerrainMemory::kCapacity> arc_{};
  std::array<double, TerrainMemory::kCapacity> roll_{};
  std::size_t n_ = 0;
  std::size_t first_known_ = 0;      ///< points before it were traced at another heading
  std::array<double, 3> arc_now_{};  ///< each axle's arc position now
  double body_pitch_rad_ = 0.0;
  Prediction out_;
};

}  // namespace rover::assist
