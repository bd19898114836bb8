#include "rover/sim_plant/register.hpp"

#include <cmath>

#include "rover/sim/sim_plant.hpp"
#include "rover/sim/terrain.hpp"
#include "rover/sim_plant/truth_source.hpp"
#include "truth_tap.hpp"

namespace rover::sim_plant {
namespace {

Result<vehicle::PlantSetup> MakeSimPlant(const vehicle::PlantContext& context) {
  const vehicle::VehicleConfig& config = context.config;
  sim::SimOptions sim;
  if (config.sim.imu == "calibrated") sim::UseCalibratedSensors(&sim);
  sim.imu_mounting = config.imu.calibration.mounting;  // the IMUs sit where the config says
  sim.geometry = config.geometry;
  auto course = sim::BuiltinCourse(config.sim.course);
  if (!course.ok()) course = sim::LoadTerrainFile(config.sim.course);
  // kNotFound: neither a built-in name nor a readable file; kParseError: a malformed file.
  if (!course.ok()) return Annotate(course.status(), "terrain");
  sim.course = *course;
  sim.seed = config.sim.seed;
  sim.sensor_noise = config.sim.sensor_noise;
  sim.joint_encoders_enabled = config.sim.joint_encoders;
  sim.start_x_m = config.sim.start_x_m;
  vehicle::PlantSetup setup;
  // The simulator's W starts at the body's start on the course (x along the unrolled
  // track), so the published profile is shifted into W as well.
  const double start_x = std::isnan(sim.start_x_m) ? sim.course.start_x_m : sim.start_x_m;
  for (const auto& p : sim.course.left) {
    setup.terrain_x_m.push_back(p.x_m - start_x);
    setup.terrain_z_m.push_back(p.z_m);
  }
  sim::DrivetrainOptions drivetrain;
  drivetrain.time_constant_s = config.sim.motor_time_constant_s;
  drivetrain.accel_limit_radps2 = config.sim.motor_accel_limit_radps2;
  drivetrain.rate_limit_radps = config.geometry.wheel_rate_limit_radps;
  auto plant = std::make_unique<sim::SimPlant>(sim, config.loop_rate_hz, config.sim.rate_hz, drivetrain);
  setup.truth_source = std::make_unique<TruthConfigurationSource>(plant->Truth());
  if (context.participant != nullptr) {
    auto tap = SimTruthTap::Create(*context.participant, config.vehicle_id, *plant);
    if (!tap.ok()) return Status(StatusCode::kUnavailable, "DDS: " + tap.status().message());
    setup.tap = std::move(tap).value();
  }
  setup.plant = std::move(plant);
  return Result<vehicle::PlantSetup>(std::move(setup));
}

}  // namespace

void RegisterSimPlant(vehicle::PlantRegistry& registry) { registry.Register("sim", MakeSimPlant); }

}  // namespace rover::sim_plant
