// estimator_sweep: the measurement aids of the in-process closed loop (the harness of
// estimator_closed_loop_test, test/support/closed_loop_harness.hpp: the simulator, the
// vehicle's own control step on the estimate, the vehicle's config), run from rest to
// x = 5.5 m and printed, never asserted:
//
//   estimator_sweep trace --course step40 --seed 1 --from 6.4 --to 7.6
//   estimator_sweep start-sweep --course step40 --seed 3 --phases 50
//   estimator_sweep degraded-sweep --enter-deg 12 --exit-deg 8 --scale 0.25 --courses step40,stairs
//
// Exit codes: 0 ok, 1 the harness met an invalid model input or a failed simulator
// step, 2 bad command line or bad --config file.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "closed_loop_harness.hpp"
#include "rover/common/format.hpp"
#include "rover/common/cli_config.hpp"
#include "rover/sim/terrain.hpp"
#include "rover/vehicle/config.hpp"

namespace {

using rover::cli::kExitOk;
using rover::cli::kExitRuntime;
using rover::cli::kExitUsage;
using rover::estimator::closed_loop::CourseSummary;
using rover::estimator::closed_loop::LoopResult;
using rover::estimator::closed_loop::LoopRun;
using rover::estimator::closed_loop::Measurements;

constexpr const char* kProgram = "estimator_sweep";

struct Args {
  std::string config_path = "config/vehicle.toml";
  // trace
  std::string trace_course = "step40";
  std::uint32_t trace_seed = 1;
  bool inertial = rover::estimator::EstimatorOptions{}.inertial_velocity;
  std::string trace_imu = "calibrated";  // as the harness's runs
  bool trace_calibration_file = false;
  bool trace_no_calibration_drive = false;
  double rest_s = 0.0;
  double trace_wz_radps = 0.0;
  double from_s = 0.0;
  double to_s = 30.0;
  // start-sweep
  std::string sweep_course = "step40";
  std::uint32_t sweep_seed = 3;
  int phases = 50;
  // degraded-sweep (NaN: the vehicle's configuration)
  double enter_deg = rover::estimator::closed_loop::kUnset;
  double exit_deg = rover::estimator::closed_loop::kUnset;
  double scale = rover::estimator::closed_loop::kUnset;
  std::vector<std::string> courses{"step40", "stairs", "ramp15", "flat", "side", "rough"};
  // imu-sweep
  std::vector<std::string> imu_courses{"flat", "step40", "stairs"};
  std::vector<std::string> imu_conditions{"calibrated", "file", "startup", "none"};
  double imu_wz_radps = 0.0;
  bool imu_no_joint_zero = false;
  bool imu_no_calibration_drive = false;
};

struct Subcommands {
  CLI::App* trace = nullptr;
  CLI::App* start_sweep = nullptr;
  CLI::App* degraded_sweep = nullptr;
  CLI::App* imu_sweep = nullptr;
};

Subcommands AddSubcommands(CLI::App& app, Args* a) {
  const CLI::IsMember course(rover::sim::BuiltinCourseNames());
  app.add_option("--config", a->config_path, "the vehicle's config file (its control step and estimator)")
      ->capture_default_str();
  Subcommands s;
  s.trace = app.add_subcommand("trace",
                               "one run's time series (truth and estimate per sample) and its measurements");
  s.trace->add_option("--course", a->trace_course, "built-in course")->check(course)->capture_default_str();
  s.trace->add_option("--seed", a->trace_seed, "simulator seed")->capture_default_str();
  s.trace->add_option("--inertial", a->inertial, "the inertial velocity (false: the odometric observer)")
      ->capture_default_str();
  s.trace->add_option("--rest", a->rest_s, "stand still this long before driving [s]")->capture_default_str();
  s.trace->add_option("--wz", a->trace_wz_radps, "the commanded yaw rate (a turning mission) [rad/s]")
      ->check(CLI::Range(-0.5, 0.5))
      ->capture_default_str();
  s.trace
      ->add_option("--imu", a->trace_imu,
                   "the simulator's IMU model: calibrated, datasheet, or config (the settings', without "
                   "their calibration file: it is not these units')")
      ->check(CLI::IsMember({"config", "datasheet", "calibrated"}))
      ->capture_default_str();
  s.trace->add_flag("--calibration-file", a->trace_calibration_file,
                    "first the calibration procedure with the half turn and the drive on the same IMUs "
                    "(rover-vehicle --calibrate --calibrate-turn --calibrate-drive), and the run loads its "
                    "file");
  s.trace->add_flag("--no-calibration-drive", a->trace_no_calibration_drive,
                    "with --calibration-file: the procedure without the drive (no yaw alignments)");
  s.trace->add_option("--from", a->from_s, "print every sample from this simulated time [s]")
      ->capture_default_str();
  s.trace->add_option("--to", a->to_s, "... up to this one [s]")->capture_default_str();
  s.start_sweep = app.add_subcommand(
      "start-sweep", "the start delayed by 0 .. N x 10 ms: each run's worst in-contact gamma error");
  s.start_sweep->add_option("--course", a->sweep_course, "built-in course")
      ->check(course)
      ->capture_default_str();
  s.start_sweep->add_option("--seed", a->sweep_seed, "simulator seed")->capture_default_str();
  s.start_sweep->add_option("--phases", a->phases, "N: the last delay, in 10 ms steps")
      ->check(CLI::Range(0, 10000))
      ->capture_default_str();
  s.degraded_sweep = app.add_subcommand(
      "degraded-sweep", "seeds 1-20 per course with the degraded mode on an uncertain estimate as given");
  s.degraded_sweep->add_option("--enter-deg", a->enter_deg,
                               "gamma sigma that enters the mode, 0 = off [deg] "
                               "(default: the vehicle's configuration)");
  s.degraded_sweep->add_option("--exit-deg", a->exit_deg,
                               "gamma sigma that leaves it [deg] (default: the "
                               "vehicle's configuration)");
  s.degraded_sweep->add_option("--scale", a->scale,
                               "the mode's limit scale (default: the vehicle's "
                               "configuration)");
  s.degraded_sweep->add_option("--courses", a->courses, "comma-separated built-in courses")
      ->delimiter(',')
      ->check(course)
      ->capture_default_str();
  s.imu_sweep = app.add_subcommand(
      "imu-sweep",
      "seeds 1-20 per course on four IMU conditions: calibrated IMUs; out of the box with the calibration "
      "procedure's file (half a turn, the drive) and the start-up calibration; with the start-up "
      "calibration alone; with neither");
  s.imu_sweep->add_option("--courses", a->imu_courses, "comma-separated built-in courses")
      ->delimiter(',')
      ->check(course)
      ->capture_default_str();
  s.imu_sweep
      ->add_option("--conditions", a->imu_conditions,
                   "comma-separated IMU conditions: calibrated, file (the procedure's file and the "
                   "start-up calibration), startup (the start-up calibration alone), none")
      ->delimiter(',')
      ->check(CLI::IsMember({"calibrated", "file", "startup", "none"}))
      ->capture_default_str();
  s.imu_sweep
      ->add_option("--wz", a->imu_wz_radps, "the commanded yaw rate of every run (a turning mission) [rad/s]")
      ->check(CLI::Range(-0.5, 0.5))
      ->capture_default_str();
  s.imu_sweep->add_flag(
      "--no-joint-zero", a->imu_no_joint_zero,
      "without the start-up calibration's zero of the joints (imu.startup_joint_zero_max_deg = 0)");
  s.imu_sweep->add_flag("--no-calibration-drive", a->imu_no_calibration_drive,
                        "the file condition's procedure without the drive (no yaw alignments)");
  return s;
}

// kExitRuntime when a run met an invalid model input or a failed simulator step (what
// the closed-loop test asserts never happens), with the counts on stderr.
int Verdict(int invalid_inputs, int failed_steps) {
  if (invalid_inputs == 0 && failed_steps == 0) return kExitOk;
  std::fprintf(stderr, "%s: %d invalid model inputs, %d failed simulator steps\n", kProgram, invalid_inputs,
               failed_steps);
  return kExitRuntime;
}

int RunTrace(const rover::vehicle::VehicleConfig& settings, const Args& a) {
  LoopRun run;
  run.course = a.trace_course.c_str();
  run.seed = a.trace_seed;
  run.inertial = a.inertial;
  run.rest_s = a.rest_s;
  run.wz_radps = a.trace_wz_radps;
  run.sim_imu = a.trace_imu == "config" ? nullptr : a.trace_imu.c_str();
  run.calibration_file = a.trace_calibration_file;
  run.calibration_drive = !a.trace_no_calibration_drive;
  run.x_end_m = 5.5;
  run.duration_s = 30.0;
  run.trace_t0_s = a.from_s;
  run.trace_t1_s = a.to_s;
  const LoopResult r = rover::estimator::closed_loop::DriveClosedLoop(settings, run);
  std::printf("%s\n", Measurements(run, r).c_str());
  return Verdict(r.invalid_inputs, r.failed_steps);
}

int RunStartSweep(const rover::vehicle::VehicleConfig& settings, const Args& a) {
  int invalid = 0;
  int failed = 0;
  for (int i = 0; i <= a.phases; ++i) {
    const LoopRun run = rover::estimator::closed_loop::StartPhaseRun(a.sweep_course.c_str(), a.sweep_seed, i);
    const LoopResult r = rover::estimator::closed_loop::DriveClosedLoop(settings, run);
    std::printf("rest %.2f s: worst gamma error %.2f deg at t=%.3f s (c/f/r %.2f %.2f %.2f) | %s\n",
                run.rest_s, r.max_gamma_deg, r.max_gamma_time_s, r.max_gamma_pod_deg[0],
                r.max_gamma_pod_deg[1], r.max_gamma_pod_deg[2], Measurements(run, r).c_str());
    invalid += r.invalid_inputs;
    failed += r.failed_steps;
  }
  return Verdict(invalid, failed);
}

// The courses in a fixed order (the long ones, 30 s, first), whatever order --courses
// names them in.
int RunDegradedSweep(const rover::vehicle::VehicleConfig& settings, const Args& a) {
  LoopRun base;
  base.uncertain_enter_deg = a.enter_deg;
  base.uncertain_exit_deg = a.exit_deg;
  base.uncertain_scale = a.scale;
  int invalid = 0;
  int failed = 0;
  for (const char* c : {"step40", "stairs", "ramp15", "flat", "side", "rough"}) {
    const std::string course(c);
    bool listed = false;
    for (const std::string& name : a.courses) listed = listed || name == course;
    if (!listed) continue;
    const bool long_course = course == "step40" || course == "stairs" || course == "ramp15";
    const CourseSummary s =
        rover::estimator::closed_loop::MeasureCourse(settings, c, long_course ? 30.0 : 10.0, base);
    invalid += s.invalid_inputs;
    failed += s.failed_steps;
  }
  return Verdict(invalid, failed);
}

// Each condition's per-course summary line: median and worst pod gamma RMS, worst alpha /
// beta RMS, seeds that reached the end.
int RunImuSweep(const rover::vehicle::VehicleConfig& settings, const Args& a) {
  struct Condition {
    const char* key;
    const char* name;
    const char* imu;
    double startup_s;
    bool calibration_file;
  };
  const Condition conditions[] = {
      {"calibrated", "calibrated IMUs", "calibrated", rover::estimator::closed_loop::kUnset, false},
      {"file", "out of the box, file + start-up", "datasheet", rover::estimator::closed_loop::kUnset, true},
      {"startup", "out of the box, start-up calibration", "datasheet", rover::estimator::closed_loop::kUnset,
       false},
      {"none", "out of the box, no start-up calibration", "datasheet", 0.0, false}};
  int invalid = 0;
  int failed = 0;
  std::vector<std::string> lines;
  for (const Condition& c : conditions) {
    bool listed = false;
    for (const std::string& key : a.imu_conditions) listed = listed || key == c.key;
    if (!listed) continue;
    for (const std::string& course : a.imu_courses) {
      LoopRun base;
      base.wz_radps = a.imu_wz_radps;
      base.joint_zero = !a.imu_no_joint_zero;
      base.sim_imu = c.imu;
      base.startup_calibration_s = c.startup_s;
      base.calibration_file = c.calibration_file;
      base.calibration_drive = !a.imu_no_calibration_drive;
      // A turning mission runs to the end of the course whatever its ground (the side
      // course's plank and what follows it are met at a slant).
      const bool long_course =
          a.imu_wz_radps != 0.0 || (course != "flat" && course != "side" && course != "rough");
      const CourseSummary r = rover::estimator::closed_loop::MeasureCourse(settings, course.c_str(),
                                                                           long_course ? 30.0 : 10.0, base);
      invalid += r.invalid_inputs;
      failed += r.failed_steps;
      lines.push_back(fmt::format(
          "{:40} {:7}: the worst pod's gamma RMS median {:6.2f} deg, worst seed {:6.2f} deg; alpha/beta RMS "
          "worst seed {:5.2f} deg; worst sample c/f/r {:5.1f} {:5.1f} {:5.1f} deg (frame-limited "
          "{:5.1f} {:5.1f} {:5.1f}); no-slip worst {:5.1f} %; rate ratio worst {:4.2f}; reached the end "
          "{}/20; the joints' zero: pods' tilt median {:4.2f} deg, worst {:4.2f}, refused {}/20",
          c.name, course, r.median_worst_pod_gamma_deg, r.worst_gamma_deg, r.worst_alpha_beta_deg,
          r.worst_sample_pod_deg[0], r.worst_sample_pod_deg[1], r.worst_sample_pod_deg[2],
          r.worst_frame_limited_pod_deg[0], r.worst_frame_limited_pod_deg[1],
          r.worst_frame_limited_pod_deg[2], 100.0 * r.worst_no_slip_share, r.worst_rate_ratio, r.reached,
          r.median_joint_zero_tilt_deg, r.worst_joint_zero_tilt_deg, r.joint_zero_refused));
    }
  }
  std::printf("\nimu-sweep summary (seeds 1-20, joint encoders off, wz %+.2f rad/s):\n", a.imu_wz_radps);
  for (const std::string& line : lines) std::printf("%s\n", line.c_str());
  return Verdict(invalid, failed);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "estimator_sweep: the estimator in closed loop in one process (the simulator, the vehicle's own "
      "control step on the estimate, the vehicle's config), from rest to x = 5.5 m; prints what it "
      "measured, asserts nothing",
      kProgram};
  app.footer(
      "Examples:\n"
      "  estimator_sweep trace --course step40 --seed 1 --from 6.4 --to 7.6\n"
      "  estimator_sweep start-sweep --course step40 --seed 3 --phases 50\n"
      "  estimator_sweep degraded-sweep --enter-deg 12 --exit-deg 8 --scale 0.25 --courses step40,stairs\n"
      "  estimator_sweep imu-sweep --courses flat,step40\n"
      "Exit codes: 0 ok, 1 an invalid model input or a failed simulator step, 2 bad command line or "
      "bad --config file.");
  app.require_subcommand(1);
  Args args;
  const Subcommands sub = AddSubcommands(app, &args);
  if (const auto code = rover::cli::ParseFlags(app, argc, argv)) return *code;

  rover::vehicle::VehicleConfig settings;
  if (const rover::Status loaded = rover::vehicle::LoadVehicleConfigFile(args.config_path, &settings);
      !loaded.ok()) {
    std::fprintf(stderr, "%s: %s\n", kProgram, loaded.message().c_str());
    return rover::cli::ExitCodeFor(loaded);
  }
  if (*sub.trace) return RunTrace(settings, args);
  if (*sub.start_sweep) return RunStartSweep(settings, args);
  if (*sub.degraded_sweep) return RunDegradedSweep(settings, args);
  if (*sub.imu_sweep) return RunImuSweep(settings, args);
  return kExitUsage;
}
