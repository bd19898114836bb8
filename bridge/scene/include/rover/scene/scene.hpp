#pragma once
// The rover as a Foxglove 3D scene: rt/rover/state + rt/rover/description in,
// foxglove::FrameTransforms and foxglove::SceneUpdate out (idl/msg/foxglove_msgs.idl).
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
};

/// model::Geometry from a description (MODEL.md defaults for anything non-finite).
[[nodiscard]] model::Geometry GeometryFromDescription(const rover::msg::VehicleDescription& description);

/// Colour of the traction ellipsoids: hue from the climb margin (red below margin_red,
/// yellow at the middle, green from margin_green), opacity from sigma relative to the
/// largest sigma seen so far (0.25 .. 0.75); grey when the margin is not finite.
[[nodiscard]] foxglove::RgbaColor TractionColor(double climb_margin, double sigma, double sigma_max,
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
  /// force and moment traction ellipsoids, a label. Each replaces the last one with
  /// its id (lifetime 0, frame-locked).
  [[nodiscard]] foxglove::SceneUpdate Update(const rover::msg::VehicleState& state);

 private:
  void AppendTerrain(const foxglove::Time& t, std::vector<foxglove::SceneEntity>* entities) const;
  void AppendTraction(const rover::msg::VehicleState& state, const foxglove::Time& t,
                      std::vector<foxglove::SceneEntity>* entities);

  SceneOptions options_;
  model::Geometry geometry_;
  rover::msg::VehicleDescription description_;
  bool has_description_ = false;
  double sigma_max_ = 0.0;
  double sigma_c_max_ = 0.0;
};

}  // namespace rover::scene
