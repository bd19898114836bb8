#pragma once
// Plants by name (docs/VEHICLE.md "Plants"): the vehicle asks the registry for the plant
// its configuration names. The DDS drivers' plant is built into rover-vehicle; the
// simulator registers itself from a plant module (rover_plant_sim.so, loaded at run time
// by the app), so that the binary that drives real hardware does not contain it. A
// module exports `extern "C" void rover_register_plants(rover::vehicle::PlantRegistry&)`
// (kPlantModuleEntry). Header only: a module needs no code of the vehicle's.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "rover/common/clock.hpp"
#include "rover/common/status.hpp"
#include "rover/hw/plant.hpp"
#include "rover/vehicle/config.hpp"
#include "rover/vehicle/cycle.hpp"

namespace rover::dds {
class Participant;
}

namespace rover::vehicle {

/// What a plant publishes next to the vehicle's state, for a plant that knows more
/// than the vehicle (a simulator's truth, on rt/rover/sim/truth). The vehicle hands it
/// each published state and never reads what it knows. Called on the state thread.
class StateTap {
 public:
  virtual ~StateTap() = default;
  /// Right before the state of `stamp_ns` is written (a reader joins the two on the
  /// state's sensor_seq).
  virtual void OnState(const CycleOutput& out, int64_t stamp_ns) = 0;
  /// Key / value pairs for rt/rover/diagnostics.
  virtual void AddDiagnostics(std::vector<std::pair<std::string, std::string>>* values) const = 0;
  /// At shutdown, after the last state: a summary line in the log.
  virtual void LogSummary() const {}
};

/// Everything a plant factory may use. `participant` is the vehicle's (plants that talk
/// DDS create their endpoints on it); it outlives the plant.
struct PlantContext {
  const VehicleConfig& config;
  dds::Participant* participant = nullptr;
  const Clock& clock;
};

struct PlantSetup {
  std::unique_ptr<hw::Plant> plant;
  /// The plant's own configuration source for `--estimator truth`, where it knows the
  /// truth (the simulator); nullptr otherwise.
  std::unique_ptr<ConfigurationSource> truth_source;
  /// What the plant publishes with each state; nullptr for none.
  std::unique_ptr<StateTap> tap;
  /// The terrain's left-track profile in W (x from the start) for rt/rover/description,
  /// where the plant knows it; empty otherwise.
  std::vector<double> terrain_x_m, terrain_z_m;
};

class PlantRegistry {
 public:
  using Factory = std::function<Result<PlantSetup>(const PlantContext&)>;

  /// A later registration of the same name replaces the earlier one.
  void Register(const std::string& name, Factory factory) { factories_[name] = std::move(factory); }
  [[nodiscard]] bool Has(const std::string& name) const { return factories_.count(name) != 0; }
  [[nodiscard]] std::vector<std::string> Names() const {
    std::vector<std::string> names;
    for (const auto& [name, factory] : factories_) names.push_back(name);
    return names;
  }
  /// kNotFound naming the known plants for an unknown name, else the factory's result.
  [[nodiscard]] Result<PlantSetup> Make(const std::string& name, const PlantContext& context) const {
    const auto it = factories_.find(name);
    if (it == factories_.end()) {
      std::string known;
      for (const auto& n : Names()) known += (known.empty() ? "" : ", ") + n;
      return Status(StatusCode::kNotFound, "no plant named '" + name + "' (known: " + known + ")");
    }
    return it->second(context);
  }

 private:
  std::map<std::string, Factory> factories_;
};

/// The symbol a plant module exports, and its signature.
inline constexpr const char* kPlantModuleEntry = "rover_register_plants";
using PlantModuleEntry = void (*)(PlantRegistry&);

}  // namespace rover::vehicle
