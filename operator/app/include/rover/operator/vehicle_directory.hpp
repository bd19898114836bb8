#pragma once
// The vehicles an operator discovers on its domain, for `rover-operator --list`: one
// row per vehicle_id heard on rt/rover/state (its mode and when it was last heard)
// with what its description says (plant, course). Pure: the caller passes the times.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace rover::op {

struct VehicleRow {
  std::string vehicle_id;
  std::string mode;  ///< ModeText of the newest state ("" before a state)
  std::string mode_detail;
  double link_age_s = -1.0;    ///< since the newest state arrived; -1 = described, never heard
  double state_rate_hz = 0.0;  ///< states heard / the time since the first
  uint64_t states = 0;
  std::string plant;  ///< from its description ("" when none arrived)
  std::string terrain;
};

class VehicleDirectory {
 public:
  void OnState(const std::string& vehicle_id, std::string mode, std::string mode_detail,
               int64_t receive_mono_ns);
  void OnDescription(const std::string& vehicle_id, std::string plant, std::string terrain);
  /// Every vehicle heard or described, by vehicle_id.
  [[nodiscard]] std::vector<VehicleRow> Rows(int64_t now_mono_ns) const;

 private:
  struct Entry {
    VehicleRow row;
    int64_t first_mono_ns = 0;
    int64_t last_mono_ns = 0;
  };
  std::map<std::string, Entry> entries_;
};

/// The rows as an aligned text table with a header line (ID, MODE, LINK AGE, RATE,
/// PLANT, COURSE, DETAIL), one line per vehicle.
[[nodiscard]] std::string FormatVehicleTable(const std::vector<VehicleRow>& rows);

}  // namespace rover::op
