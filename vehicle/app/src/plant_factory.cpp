#include "plant_factory.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "dds_plant.hpp"
#include "rover/common/log.hpp"
#include "rover/vehicle/estimator_source.hpp"

namespace rover::vehicle {
namespace {

std::string ExecutableDir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

// Loads rover_plant_<name>.so from the first directory that has it and lets it
// register its plants. The module stays loaded for the life of the process: the plant
// it makes runs its code until the end.
Status LoadPlantModule(const std::string& name, PlantRegistry* registry) {
  const std::string file = "rover_plant_" + name + ".so";
  std::string searched;
  for (const auto& dir : PlantModuleDirs()) {
    const std::filesystem::path path = std::filesystem::path(dir) / file;
    searched += (searched.empty() ? "" : ", ") + dir;
    if (!std::filesystem::exists(path)) continue;
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      return Status(StatusCode::kUnavailable, "plant module " + path.string() + ": " + dlerror());
    }
    auto* entry = reinterpret_cast<PlantModuleEntry>(dlsym(handle, kPlantModuleEntry));
    if (entry == nullptr) {
      return Status(StatusCode::kUnavailable,
                    "plant module " + path.string() + " has no " + kPlantModuleEntry);
    }
    entry(*registry);
    ROVER_LOG_DEBUG("plant module {} loaded", path.string());
    return Status::Ok();
  }
  return Status(StatusCode::kNotFound, "no plant named '" + name + "': built in is 'dds', and no " + file +
                                           " in " + (searched.empty() ? "(no plant directory)" : searched));
}

}  // namespace

std::vector<std::string> PlantModuleDirs() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("ROVER_PLANT_PATH"); env != nullptr) {
    std::stringstream list(env);
    for (std::string dir; std::getline(list, dir, ':');) {
      if (!dir.empty()) dirs.push_back(dir);
    }
  }
  if (const std::string exe_dir = ExecutableDir(); !exe_dir.empty()) {
    dirs.push_back(
        (std::filesystem::path(exe_dir) / ".." / "lib" / "roverlink" / "plants").lexically_normal());
  }
  return dirs;
}

Result<PlantSetup> MakePlant(const VehicleConfig& config, dds::Participant& participant, const Clock& clock) {
  PlantRegistry registry;
  registry.Register("dds", MakeDdsPlant);
  if (!registry.Has(config.plant)) {
    if (Status loaded = LoadPlantModule(config.plant, &registry); !loaded.ok()) return loaded;
  }
  return registry.Make(config.plant, PlantContext{config, &participant, clock});
}

Result<std::unique_ptr<ConfigurationSource>> MakeConfigurationSource(const VehicleConfig& config,
                                                                     const std::string& estimator,
                                                                     PlantSetup* setup) {
  using Source = std::unique_ptr<ConfigurationSource>;
  if (estimator != "truth") return Source(MakeEstimatorSource(config));
  if (setup->truth_source == nullptr) {
    return Status(
        StatusCode::kInvalidArgument,
        "--estimator truth needs a plant that knows the truth (the simulator), not '" + config.plant + "'");
  }
  return std::move(setup->truth_source);
}

}  // namespace rover::vehicle
