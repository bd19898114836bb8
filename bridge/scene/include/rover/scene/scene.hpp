#pragma once
// The rover as a Foxglove 3D scene: rt/rover/state + rt/rover/description in,
// foxglove::FrameTransforms and foxglove::SceneUpdate out (idl/msg/foxglove_msgs.idl);
// rt/rover/prediction in, the predicted pod poses (ghosts) and the command's path out.
// Pure: no DDS, no clocks; the pod and contact frames come from the kineto-static
// model (model::ComputePodFrames), the traction ellipsoids are the ones the vehicle
// computed with the model and sent in its state. Frames and colours: docs/LIVE.md.
//
// Frame tree: world -> body -> pod_central | pod_front | pod_rear
//             pod_X -> wheel_X_right, wheel_X_left, contact_X (the contact frame K)
#include <string>
#include <vector>

#include "foxglove_msgs.h"
#include "rover/model/geometry.hpp"
#include "rover_msgs.h"

namespace rover::scene {

struct SceneOptions {
  std::string world_frame = "world";
  /// [m/N] drawn length of the force ellipsoid's semi-axes per newton.
  double force_scale_m_per_n = 0.001;
  /// [m/(N m)] drawn length of the moment ellipsoid's semi-axes per newton metre.
  double moment_scale_m_per_nm = 0.002;
  /// [m] where the ellipsoids' centres sit in the body frame (above the body, so the
  /// body does not hide them).
  double force_ellipsoid_height_m = 0.9;
  double moment_ellipsoid_height_m = 1.8;
  /// Climb margins (available / required push) mapped to red (<= low) and green (>= high).
  double margin_red = 0.8;
  double margin_green = 1.2;
  /// Prediction ghosts: one set of three axles every this much of the central axle's
  /// travel [m] (the prediction has a sample every 5 cm), and their opacity.
  double ghost_every_m = 0.25;
  double ghost_alpha = 0.35;
  /// A prediction stamped this long before the state is no longer drawn [s].
  double prediction_max_age_s = 1.0;
};

/// model::Geometry from a description (MODEL.md defaults for anything non-finite).
[[nodiscard]] model::Geometry GeometryFromDescription(const rover::msg::VehicleDescription& description);

/// Colour of the traction ellipsoids: hue from the climb margin (red below margin_red,
/// yellow at the middle, green from margin_green), opacity from sigma relative to the
/// largest sigma seen so far (0.25 .. 0.75); grey when the margin is not finite.
[[nodiscard]] foxglove::RgbaColor TractionColor(double climb_margin, double sigma, double sigma_max,
                                                const SceneOptions& options);

/// Colour of a prediction ghost: green at stability >= the prediction's stability_warn,
/// amber below it, red below its stability_critical (the vehicle's thresholds), grey
/// where the pod stands on ground nobody traced (known false) or the stability is not
/// finite; alpha is the options' ghost_alpha.
[[nodiscard]] foxglove::RgbaColor GhostColor(double stability, bool known,
                                             const rover::msg::Prediction& prediction,
                                             const SceneOptions& options);

class SceneBuilder {
 public:
  explicit SceneBuilder(SceneOptions options = {}) : options_(std::move(options)) {}

  /// Geometry and terrain; until called, MODEL.md's default geometry and no terrain.
  void SetDescription(const rover::msg::VehicleDescription& description);
  [[nodiscard]] bool has_description() const { return has_description_; }

  /// Every frame of the tree at the state's time (cheap: call at the state rate).
  [[nodiscard]] foxglove::FrameTransforms Transforms(const rover::msg::VehicleState& state) const;
  /// The entities: body, pod links, wheels, contact-frame arrows, terrain profile,
  /// force and moment traction ellipsoids, a label, and the prediction's. Each
  /// replaces the last one with its id (lifetime 0, frame-locked).
  ///
  /// The prediction is drawn in the fixed frame (world_frame): the state's pose and
  /// the prediction's axle_odom_m and path are both in the vehicle's odometry frame,
  /// so no transform is applied. Its entities: "prediction_ghosts" (every
  /// ghost_every_m a translucent bar across the track at each axle and a line
  /// through the three axles, coloured by GhostColor), "prediction_path" (the command's path over 2 s,
  /// on the ground predicted under the central axle) and "prediction_risers" (a post
  /// and a label per riser). They are sent empty, clearing what was drawn, while
  /// there is no prediction of the state's vehicle_id, it is not valid, or it was
  /// stamped more than prediction_max_age_s before the state.
  [[nodiscard]] foxglove::SceneUpdate Update(const rover::msg::VehicleState& state);
  /// The newest rt/rover/prediction; Update() draws it (one SceneUpdate holds the
  /// whole scene, so a panel that keeps the last update shows the ghosts too).
  void SetPrediction(const rover::msg::Prediction& prediction);

 private:
  void AppendTerrain(const foxglove::Time& t, std::vector<foxglove::SceneEntity>* entities) const;
  void AppendTraction(const rover::msg::VehicleState& state, const foxglove::Time& t,
                      std::vector<foxglove::SceneEntity>* entities);
  void AppendPrediction(const rover::msg::VehicleState& state, const foxglove::Time& t,
                        std::vector<foxglove::SceneEntity>* entities) const;
  [[nodiscard]] foxglove::SceneEntity Ghosts(const rover::msg::Prediction& p, const foxglove::Time& t) const;
  [[nodiscard]] foxglove::SceneEntity Path(const rover::msg::Prediction& p, const foxglove::Time& t) const;
  [[nodiscard]] foxglove::SceneEntity Risers(const rover::msg::Prediction& p, const foxglove::Time& t) const;

  SceneOptions options_;
  model::Geometry geometry_;
  rover::msg::VehicleDescription description_;
  bool has_description_ = false;
  rover::msg::Prediction prediction_;
  bool has_prediction_ = false;
  double sigma_max_ = 0.0;
  double sigma_c_max_ = 0.0;
};

}  // namespace rover::scene
