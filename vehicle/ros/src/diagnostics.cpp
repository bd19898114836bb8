#include "rover/ros/diagnostics.hpp"

#include <cstdio>

namespace rover::ros {
namespace {
std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
std::string Num(uint64_t v) { return std::to_string(v); }
}  // namespace

std::vector<DiagnosticStatus> BuildDiagnostics(const DiagnosticsInput& in, const DiagnosticThresholds& th,
                                               const std::string& name_prefix) {
  std::vector<DiagnosticStatus> out;
  const double period_s = in.loop_rate_hz > 0 ? 1.0 / in.loop_rate_hz : 0.0;

  DiagnosticStatus loop{Level::kOk, name_prefix + "control loop", "on time", in.hardware_id, {}};
  if (in.cycles == 0) {
    loop.level = Level::kStale;
    loop.message = "no cycle yet";
  } else if (in.period_p99_s > th.period_p99_error * period_s) {
    loop.level = Level::kError;
    loop.message = "period p99 far beyond nominal";
  } else if (in.missed_deadlines > 0 || in.period_p99_s > th.period_p99_warn * period_s ||
             in.compute_p99_s > th.compute_p99_warn * period_s) {
    loop.level = Level::kWarn;
    loop.message = in.missed_deadlines > 0 ? "missed deadlines" : "late or slow cycles";
  }
  loop.values = {{"rate_hz", Num(in.loop_rate_hz)},
                 {"period_p50_ms", Num(in.period_p50_s * 1e3)},
                 {"period_p99_ms", Num(in.period_p99_s * 1e3)},
                 {"period_max_ms", Num(in.period_max_s * 1e3)},
                 {"compute_p99_us", Num(in.compute_p99_s * 1e6)},
                 {"missed_deadlines_last_period", Num(in.missed_deadlines)},
                 {"cycles", Num(in.cycles)}};
  out.push_back(std::move(loop));

  DiagnosticStatus wd{Level::kOk, name_prefix + "watchdog", "commands fresh", in.hardware_id, {}};
  if (in.estop_latched) {
    wd.level = Level::kError;
    wd.message = "emergency stop latched";
  } else if (in.watchdog_stopped) {
    wd.level = Level::kWarn;
    wd.message = "stopped: no valid command within cmd_timeout";
  } else if (!in.ever_commanded) {
    wd.message = "no command yet";
  }
  wd.values = {{"mode", in.mode},
               {"mode_detail", in.mode_detail},
               {"watchdog_trips", Num(in.watchdog_trips)},
               {"estop_latched", in.estop_latched ? "true" : "false"}};
  out.push_back(std::move(wd));

  DiagnosticStatus src{Level::kOk,
                       name_prefix + "command source",
                       in.source.empty() ? "no active source" : in.source,
                       in.hardware_id,
                       {}};
  if (in.rejected > 0) {
    src.level = Level::kWarn;
    src.message = "rejected commands in the last period";
  }
  src.values = {{"source", in.source},
                {"command_rate_hz", Num(in.command_rate_hz)},
                {"command_age_s", Num(in.command_age_s)},
                {"rejected_last_period", Num(in.rejected)},
                {"rejected_stale_cmd_vel_last_period", Num(in.rejected_stale_cmd_vel)},
                {"rejected_total", Num(in.rejected_total)},
                {"event_driven", in.event_driven ? "true" : "false"}};
  out.push_back(std::move(src));

  DiagnosticStatus est{Level::kOk, name_prefix + "estimator", "tracking", in.hardware_id, {}};
  if (!in.estimate_valid) {
    est.level = Level::kError;
    est.message = "no estimate (no sensor data)";
  } else if (in.alpha_sigma_max_rad > th.estimator_alpha_sigma_warn_rad ||
             in.gamma_sigma_max_rad > th.estimator_gamma_sigma_warn_rad) {
    est.level = Level::kWarn;
    est.message = "estimate uncertain";
  } else if (!in.front_in_contact || !in.rear_in_contact) {
    est.level = Level::kWarn;
    est.message = "an end pod lost contact";
  } else if (in.singular) {
    est.level = Level::kWarn;
    est.message = "near a singular configuration";
  }
  est.values = {{"valid", in.estimate_valid ? "true" : "false"},
                {"alpha_beta_sigma_max_deg", Num(in.alpha_sigma_max_rad * 57.29577951308232)},
                {"gamma_sigma_max_deg", Num(in.gamma_sigma_max_rad * 57.29577951308232)},
                {"front_in_contact", in.front_in_contact ? "true" : "false"},
                {"rear_in_contact", in.rear_in_contact ? "true" : "false"},
                {"singular", in.singular ? "true" : "false"}};
  out.push_back(std::move(est));

  DiagnosticStatus plant{Level::kOk, name_prefix + "plant", in.plant_kind, in.hardware_id, {}};
  if (!in.plant_healthy) {
    plant.level = Level::kError;
    plant.message = in.plant_detail.empty() ? "unhealthy" : in.plant_detail;
  }
  plant.values = {
      {"kind", in.plant_kind}, {"healthy", in.plant_healthy ? "true" : "false"}, {"detail", in.plant_detail}};
  out.push_back(std::move(plant));
  return out;
}

}  // namespace rover::ros
