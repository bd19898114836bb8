// rover-model: evaluates the kineto-static model (docs/MODEL.md) for one configuration
// and one body twist given as flags, and prints the result as JSON on stdout.
//
//   rover-model --gamma1-deg -30 --vx 0.5 --wz 0.2 --step-height 0.4
//
// Exit codes: 0 success, 2 bad command line or bad --config file.
#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "rover/common/cli_config.hpp"
#include "rover/model/config.hpp"
#include "rover/model/model.hpp"
#include "rover/common/units.hpp"

namespace {

using rover::kDegToRad;
using rover::cli::kExitUsage;

template <typename Derived>
nlohmann::json ToJson(const Eigen::MatrixBase<Derived>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i) + 0.0);  // -0.0 -> 0.0
  return a;
}

// Matrix as a list of rows.
template <typename Derived>
nlohmann::json RowsToJson(const Eigen::MatrixBase<Derived>& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) rows.push_back(ToJson(m.row(r).transpose()));
  return rows;
}

nlohmann::json TwistToJson(const rover::model::Twist& V) {
  return {{"angular_radps", ToJson(V.angular())}, {"linear_mps", ToJson(V.linear())}};
}

nlohmann::json EllipsoidToJson(const rover::model::Ellipsoid3& e) {
  // axes: one unit vector per semi-axis, in the same order.
  return {{"semi_axes", ToJson(e.semi_axes)}, {"axes", RowsToJson(e.axes.transpose())}};
}

nlohmann::json RowList(std::uint8_t bits) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < 6; ++i) {
    if ((bits >> i) & 1U) a.push_back(i);
  }
  return a;
}

/// The command line: a configuration [deg], a body twist, the climb check's inputs.
struct Args {
  double a1 = 0, b1 = 0, g1 = 0, a2 = 0, b2 = 0, g2 = 0, g0 = 0;
  double wx = 0, wy = 0, wz = 0, vx = 0, vy = 0, vz = 0;
  double step_height_m = 0.40;
  double rate_limit = NAN;    ///< NaN: the geometry's
  double torque_limit = NAN;  ///< NaN: the geometry's
  double front_load = NAN;    ///< NaN: DefaultClimbLoads
  double pushing_load = NAN;  ///< NaN: DefaultClimbLoads
  std::string config_path;
};

void AddOptions(CLI::App& app, Args* a) {
  app.add_option("--alpha1-deg", a->a1, "front pod pitch joint angle alpha1 [deg]");
  app.add_option("--beta1-deg", a->b1, "front pod roll joint angle beta1 [deg]");
  app.add_option("--gamma1-deg", a->g1, "front pod contact angle gamma1 [deg] (-90: vertical face)");
  app.add_option("--alpha2-deg", a->a2, "rear pod pitch joint angle alpha2 [deg]");
  app.add_option("--beta2-deg", a->b2, "rear pod roll joint angle beta2 [deg]");
  app.add_option("--gamma2-deg", a->g2, "rear pod contact angle gamma2 [deg]");
  app.add_option("--gamma0-deg", a->g0, "central pod contact angle gamma0 [deg]");
  app.add_option("--wx", a->wx, "body roll rate [rad/s] (not controllable)");
  app.add_option("--wy", a->wy, "body pitch rate [rad/s], positive = nose down");
  app.add_option("--wz", a->wz, "body yaw rate [rad/s]");
  app.add_option("--vx", a->vx, "body forward velocity at O [m/s]");
  app.add_option("--vy", a->vy, "body lateral velocity at O [m/s] (not controllable)");
  app.add_option("--vz", a->vz, "body vertical velocity at O [m/s]");
  app.add_option("--step-height", a->step_height_m, "step height for the climb check [m]")
      ->capture_default_str();
  app.add_option("--wheel-rate-limit", a->rate_limit,
                 "per-wheel |rate| limit [rad/s] (default: geometry's; <= 0 disables)");
  app.add_option("--torque-limit", a->torque_limit,
                 "per-wheel |torque| limit scaling the ellipsoids [N m] (default: geometry's)");
  app.add_option("--front-load", a->front_load,
                 "climb check: load P on the front pod [N] (default: front mass * g)");
  app.add_option("--pushing-load", a->pushing_load,
                 "climb check: normal load on the pushing pods [N] (default: (central + rear) "
                 "mass * g)");
  app.add_option("--config", a->config_path,
                 "TOML file whose [geometry] table overrides MODEL.md's default geometry");
}

nlohmann::json FiniteOrInf(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json("inf"); }

/// The model at the command line's configuration and twist, as the JSON document
/// rover-model prints.
nlohmann::json Evaluate(const rover::model::Geometry& geometry, const Args& a) {
  using namespace rover::model;  // NOLINT(google-build-using-namespace): small tool
  const double rate_limit = std::isnan(a.rate_limit) ? geometry.wheel_rate_limit_radps : a.rate_limit;
  const double torque_limit = std::isnan(a.torque_limit) ? geometry.wheel_torque_limit_nm : a.torque_limit;
  ClimbLoads loads = DefaultClimbLoads(geometry);
  if (!std::isnan(a.front_load)) loads.front_pod_load_n = a.front_load;
  if (!std::isnan(a.pushing_load)) loads.pushing_normal_load_n = a.pushing_load;

  Configuration config;
  config.front = {a.a1 * kDegToRad, a.b1 * kDegToRad, a.g1 * kDegToRad};
  config.rear = {a.a2 * kDegToRad, a.b2 * kDegToRad, a.g2 * kDegToRad};
  config.gamma0_rad = a.g0 * kDegToRad;
  const Twist V_WB_B(Eigen::Vector3d(a.wx, a.wy, a.wz), Eigen::Vector3d(a.vx, a.vy, a.vz));

  const ReciprocalSystem rs = ComputeReciprocalSystem(geometry, config);
  const InverseResult inv = InverseVelocity(geometry, rs, V_WB_B, rate_limit);
  const ForwardResult fwd = ForwardVelocity(geometry, rs, inv.wheel_rates_radps);
  const TractionResult tr = Traction(geometry, rs, config, torque_limit);
  const ClimbCheck climb = StepClimb(geometry, a.step_height_m, loads);

  nlohmann::json out;
  out["configuration_deg"] = {{"alpha1", a.a1}, {"beta1", a.b1},  {"gamma1", a.g1}, {"alpha2", a.a2},
                              {"beta2", a.b2},  {"gamma2", a.g2}, {"gamma0", a.g0}};
  out["twist_command"] = TwistToJson(V_WB_B);
  out["b_diag"] = ToJson(rs.b_diag);
  out["D"] = RowsToJson(rs.D);
  out["qa"] = ToJson(inv.qa);
  out["wheel_rates_radps"] = ToJson(inv.wheel_rates_radps);
  out["wheel_rate_limit_radps"] = rate_limit;
  out["saturation_scale"] = inv.saturation_scale;
  out["saturated"] = inv.saturated;
  out["singular"] = inv.singular;
  out["singular_rows"] = RowList(inv.singular_rows);
  out["degenerate_rows"] = RowList(rs.degenerate_rows);
  out["b_min_abs"] = inv.b_min_abs;
  out["d_condition"] = FiniteOrInf(inv.d_condition);
  out["d_rank"] = inv.d_rank;
  out["invalid_input"] = inv.invalid_input;
  out["forward"] = {{"twist", TwistToJson(fwd.V_WB_B)},
                    {"residual", ToJson(fwd.residual)},
                    {"residual_norm", fwd.residual_norm},
                    {"rank", fwd.rank}};
  out["traction"] = {{"torque_limit_nm", torque_limit},
                     {"sigma", tr.sigma},
                     {"sigma_c", tr.sigma_c},
                     {"force_ellipsoid_n", EllipsoidToJson(tr.force)},
                     {"moment_ellipsoid_nm", EllipsoidToJson(tr.moment)},
                     {"sagittal_ellipse_n",
                      {{"semi_axes", ToJson(tr.sagittal.semi_axes)},
                       {"major_axis_elevation_deg", tr.sagittal.major_axis_elevation_rad / kDegToRad}}}};
  out["climb"] = {{"step_height_m", a.step_height_m},
                  {"front_pod_load_n", loads.front_pod_load_n},
                  {"pushing_normal_load_n", loads.pushing_normal_load_n},
                  {"required_push_n", FiniteOrInf(climb.required_push_n)},
                  {"available_push_n", climb.available_push_n},
                  {"margin", climb.margin},
                  {"climbable", climb.climbable},
                  {"eq11_valid", climb.eq11_valid}};
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "rover-model: evaluate the rover's kineto-static model (docs/MODEL.md) for one\n"
      "configuration and one commanded body twist V_WB_B ([omega; v] at O in B), and\n"
      "print JSON: B's diagonal, D, q_a = (wz1, vx1, wz0, vx0, wz2, vx2), the six wheel\n"
      "rates [front R, front L, central R, central L, rear R, rear L] after saturation,\n"
      "the forward model of those rates, sigma, sigma_c, force/moment ellipsoids, the\n"
      "sagittal fx-fz ellipse and the step-climb margin (paper eq. 11).\n"
      "Angles: rotations about y are right-handed (positive = nose down)."};
  app.footer(
      "Example:\n"
      "  rover-model --gamma1-deg -30 --alpha1-deg -10 --vx 0.5 --wz 0.2 --step-height 0.4\n"
      "Exit codes: 0 ok, 2 bad command line or bad --config file.");

  Args args;
  // The config first (pass 1), so that the flags below override the geometry it sets.
  rover::model::Geometry geometry;
  if (const auto code = rover::cli::LoadConfigFile(
          "rover-model", argc, argv, &args.config_path, [&](const std::string& path) {
            return rover::Annotate(rover::model::LoadGeometryFromTomlFile(path, &geometry), "--config");
          })) {
    return *code;
  }
  AddOptions(app, &args);
  if (const auto code = rover::cli::ParseFlags(app, argc, argv)) return *code;

  for (double v : {args.a1, args.b1, args.g1, args.a2, args.b2, args.g2, args.g0, args.wx, args.wy, args.wz,
                   args.vx, args.vy, args.vz, args.step_height_m}) {
    if (!std::isfinite(v)) {
      std::cerr << "rover-model: every angle, rate and the step height must be finite\n";
      return kExitUsage;
    }
  }
  std::cout << Evaluate(geometry, args).dump(2) << "\n";
  return 0;
}
