#include "plant_factory.hpp"

#include <cmath>

#include "dds_plant.hpp"
#include "estimator_source.hpp"
#include "rover/sim/sim_plant.hpp"
#include "rover/sim/terrain.hpp"

namespace rover::vehicle {
namespace {

Result<PlantSetup> MakeSimPlant(const VehicleConfig& config) {
  sim::SimOptions sim;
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
  PlantSetup setup;
  // The simulator's W starts at the body's start on the course (x along the unrolled
  // track), so the published profile is shifted into W as well.
  const double start_x = std::isnan(sim.start_x_m) ? sim.course.start_x_m : sim.start_x_m;
  for (const auto& p : sim.course.left) {
    setup.terrain_x_m.push_back(p.x_m - start_x);
    setup.terrain_z_m.push_back(p.z_m);
  }
  auto plant = std::make_unique<sim::SimPlant>(sim, config.loop_rate_hz, config.sim.rate_hz);
  setup.truth = plant->Truth();
  setup.plant = std::move(plant);
  return Result<PlantSetup>(std::move(setup));
}

}  // namespace

Result<PlantSetup> MakePlant(const VehicleConfig& config, dds::Participant& participant, const Clock& clock) {
  if (config.plant == "sim") return MakeSimPlant(config);
  auto plant = DdsPlant::Create(participant, config.vehicle_id, config.sensor_timeout_s, clock);
  if (!plant.ok()) return plant.status();
  PlantSetup setup;
  setup.plant = std::move(plant).value();
  return Result<PlantSetup>(std::move(setup));
}

Result<std::unique_ptr<ConfigurationSource>> MakeConfigurationSource(const VehicleConfig& config,
                                                                     const std::string& estimator,
                                                                     const sim::GroundTruth* truth) {
  using Source = std::unique_ptr<ConfigurationSource>;
  if (estimator != "truth") return Source(MakeEstimatorSource(config));
  if (truth == nullptr) {
    return Status(StatusCode::kInvalidArgument, "--estimator truth needs the simulator plant");
  }
  return Source(std::make_unique<TruthConfigurationSource>(truth));
}

int ExitCodeFor(const Status& status) {
  switch (status.code()) {
    case StatusCode::kInvalidArgument:
    case StatusCode::kNotFound:
    case StatusCode::kParseError: return 2;
    // Everything else is the machine's failure, not the user's: kUnavailable (DDS, a
    // device), kIoError, and kInternal, which includes running out of memory while
    // the terrain parses (sim::ParseTerrain). The parser bounds every course (length,
    // height, stair count), so no valid-looking file can ask for that much memory: the
    // same file may load on the next try, and exit code 2 would wrongly tell the user
    // to change the configuration. A resource failure is a runtime failure: 1.
    default: return 1;
  }
}

}  // namespace rover::vehicle
