#include "rover/operator/vehicle_directory.hpp"

#include <algorithm>
#include <array>

#include "rover/common/format.hpp"

namespace rover::op {

void VehicleDirectory::OnState(const std::string& vehicle_id, std::string mode, std::string mode_detail,
                               int64_t receive_mono_ns) {
  auto [it, first] = entries_.try_emplace(vehicle_id);
  Entry& e = it->second;
  if (first || e.row.states == 0) e.first_mono_ns = receive_mono_ns;
  e.row.vehicle_id = vehicle_id;
  e.row.mode = std::move(mode);
  e.row.mode_detail = std::move(mode_detail);
  e.last_mono_ns = receive_mono_ns;
  ++e.row.states;
}

void VehicleDirectory::OnDescription(const std::string& vehicle_id, std::string plant, std::string terrain) {
  Entry& e = entries_[vehicle_id];
  e.row.vehicle_id = vehicle_id;
  e.row.plant = std::move(plant);
  e.row.terrain = std::move(terrain);
}

std::vector<VehicleRow> VehicleDirectory::Rows(int64_t now_mono_ns) const {
  std::vector<VehicleRow> rows;
  rows.reserve(entries_.size());
  for (const auto& [id, e] : entries_) {
    VehicleRow row = e.row;
    if (row.states > 0) {
      row.link_age_s = static_cast<double>(now_mono_ns - e.last_mono_ns) * 1e-9;
      const double span_s = static_cast<double>(e.last_mono_ns - e.first_mono_ns) * 1e-9;
      row.state_rate_hz = row.states > 1 && span_s > 0.0 ? static_cast<double>(row.states - 1) / span_s : 0.0;
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string FormatVehicleTable(const std::vector<VehicleRow>& rows) {
  constexpr std::size_t kColumns = 7;
  std::vector<std::array<std::string, kColumns>> cells;
  cells.push_back({"ID", "MODE", "LINK AGE", "RATE", "PLANT", "COURSE", "DETAIL"});
  for (const VehicleRow& r : rows) {
    const bool heard = r.states > 0;
    cells.push_back({r.vehicle_id, heard ? r.mode : "-",
                     heard ? fmt::format("{:.2f} s", r.link_age_s) : "never",
                     heard ? fmt::format("{:.1f} Hz", r.state_rate_hz) : "-", r.plant.empty() ? "-" : r.plant,
                     r.terrain.empty() ? "-" : r.terrain, r.mode_detail});
  }
  std::array<std::size_t, kColumns> width{};
  for (const auto& line : cells) {
    for (std::size_t c = 0; c < kColumns; ++c) width[c] = std::max(width[c], line[c].size());
  }
  std::string out;
  for (const auto& line : cells) {
    std::string text;
    for (std::size_t c = 0; c < kColumns; ++c) {
      text += line[c];
      if (c + 1 < kColumns) text += std::string(width[c] - line[c].size() + 2, ' ');
    }
    while (!text.empty() && text.back() == ' ') text.pop_back();
    out += text;
    out += '\n';
  }
  return out;
}

}  // namespace rover::op
