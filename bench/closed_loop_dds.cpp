// The closed loop over real drivers against the in-process simulator (docs/BENCHMARKS.md
// "Closed loop over rover-sim"): for each course and seed, rover-vehicle drives on its
// estimate (joint encoders off, from rest, 0.3 m/s) over the in-process simulator, over
// rover-sim as a second process (DDS between them, the default localhost transport), and
// over rover-sim with frames jittered by up to 2 ms and 1 % dropped; each run is scored
// from its recording (tests/support/run_score.hpp). Prints one markdown row per run and
// per course the largest gamma difference to the in-process run of the same seed. Every
// run is a live drive of several processes, so the whole set (6 courses x 5 seeds x 3
// plants) takes a while; its duration is with the figures in docs/BENCHMARKS.md.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "live_run.hpp"
#include "process.hpp"

namespace {

using rover::testing::LiveRunOptions;
using rover::testing::LiveRunResult;

struct Variant {
  const char* name;
  const char* plant;
  std::vector<std::string> sim_args;
};

struct CourseWorst {
  double gamma_deg = 0.0;         ///< worst pod RMS of any run
  double delta_dds_deg = 0.0;     ///< largest |dds - in process|, any pod and seed
  double delta_jitter_deg = 0.0;  ///< the same with jitter and drops
  double no_slip_share = 1.0;     ///< lowest
  int reached = 0, runs = 0;
  double position_error_share = 0.0;  ///< largest end position error / path
  double heading_error_deg = 0.0;
};

double Distance(const std::string& course) {
  // As the in-process measurement: the climbing courses to x = 5.5 m (4.5 m from the
  // start), the others 3 m.
  return course == "step40" || course == "stairs" || course == "ramp15" ? 4.5 : 3.0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"closed_loop_dds: the vehicle over rover-sim against the in-process simulator",
               "closed_loop_dds"};
  std::string bin_dir = "build/bin";
  std::string out_dir = "bench-results/closed_loop_dds";
  std::vector<std::string> courses{"step40", "stairs", "ramp15", "flat", "side", "rough"};
  unsigned seeds = 5;
  std::vector<std::string> sim_extra;
  std::vector<std::string> vehicle_extra;
  std::vector<std::string> only;
  bool record_plant = false;
  app.add_option("--bin-dir", bin_dir, "where rover-vehicle, rover-sim, rover-bridge and test_commander are");
  app.add_option("--out-dir", out_dir, "recordings and logs");
  app.add_option("--course", courses, "courses (default: all six)");
  app.add_option("--seeds", seeds, "seeds 1..N per course")->check(CLI::Range(1u, 20u));
  app.add_option("--sim-arg", sim_extra, "an extra rover-sim argument for every rover-sim run (repeat)");
  app.add_option("--vehicle-arg", vehicle_extra, "an extra rover-vehicle argument for every run (repeat)");
  app.add_option("--plant", only, "only these plants: sim, dds, dds-jitter (default: all three)");
  app.add_flag("--record-plant", record_plant,
               "also record rt/rover/sensors, rt/rover/wheel_cmd and the diagnostics (to replay a run)");
  CLI11_PARSE(app, argc, argv);
  const rover::testing::LiveBinaries binaries{bin_dir + "/rover-vehicle", bin_dir + "/rover-sim",
                                              bin_dir + "/rover-bridge", bin_dir + "/test_commander"};
  const std::vector<Variant> variants{
      {"in process", "sim", {}},
      {"rover-sim", "dds", {}},
      {"rover-sim, 2 ms jitter, 1 % dropped", "dds", {"--fault-jitter-s", "0.002", "--fault-drop", "0.01"}}};
  const std::vector<std::string> keys{"sim", "dds", "dds-jitter"};
  std::printf(
      "| course | seed | plant | gamma RMS front / central / rear [deg] | no-slip | travelled [m] | pose "
      "error | heading error |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (const std::string& course : courses) {
    CourseWorst worst;
    for (unsigned seed = 1; seed <= seeds; ++seed) {
      std::array<double, 3> in_process{};
      for (std::size_t v = 0; v < variants.size(); ++v) {
        if (!only.empty() && std::find(only.begin(), only.end(), keys[v]) == only.end()) continue;
        LiveRunOptions o;
        o.plant = variants[v].plant;
        o.sim_args = variants[v].sim_args;
        o.vehicle_args = vehicle_extra;
        if (o.plant == "dds") o.sim_args.insert(o.sim_args.end(), sim_extra.begin(), sim_extra.end());
        o.course = course;
        o.seed = seed;
        o.distance_m = Distance(course);
        o.timeout_s = 40.0;
        o.domain = rover::testing::FreshDomainId();
        o.out_dir = out_dir + "/" + keys[v];  // one folder per plant: the recordings' names are the same
        o.record_plant = record_plant;
        std::fprintf(stderr, "closed_loop_dds: %s seed %u, %s ...\n", course.c_str(), seed, variants[v].name);
        const LiveRunResult r = rover::testing::RunClosedLoop(binaries, o);
        if (!r.ok) {
          std::fprintf(stderr, "closed_loop_dds: %s\n", r.error.c_str());
          return 1;
        }
        std::fprintf(stderr, "closed_loop_dds: %s\n", r.score.Describe().c_str());
        const auto& g = r.score.gamma.rms_deg;
        std::printf("| %s | %u | %s | %.2f / %.2f / %.2f | %.1f %% | %.2f | %.3f m / %.2f m | %.2f deg |\n",
                    course.c_str(), seed, variants[v].name, g[0], g[1], g[2], 100.0 * r.score.no_slip_share(),
                    r.score.travelled_m(), r.score.position_error_m, r.score.path_m,
                    r.score.heading_error_deg);
        std::fflush(stdout);
        ++worst.runs;
        worst.reached += r.score.travelled_m() >= o.distance_m - 0.05 ? 1 : 0;
        worst.gamma_deg = std::max(worst.gamma_deg, r.score.worst_gamma_rms_deg());
        worst.no_slip_share = std::min(worst.no_slip_share, r.score.no_slip_share());
        worst.position_error_share =
            std::max(worst.position_error_share, r.score.position_error_m / std::max(0.1, r.score.path_m));
        worst.heading_error_deg = std::max(worst.heading_error_deg, std::abs(r.score.heading_error_deg));
        for (std::size_t j = 0; j < 3; ++j) {
          if (v == 0) in_process[j] = g[j];
          double& delta = v == 1 ? worst.delta_dds_deg : worst.delta_jitter_deg;
          if (v > 0) delta = std::max(delta, std::abs(g[j] - in_process[j]));
        }
      }
    }
    std::printf(
        "| **%s** | %u seeds | worst | gamma %.2f deg; rover-sim - in process <= %.2f deg, with jitter and "
        "drops <= %.2f deg "
        "| %.1f %% | %d / %d reached | position <= %.1f %% of the path | <= %.2f deg |\n",
        course.c_str(), seeds, worst.gamma_deg, worst.delta_dds_deg, worst.delta_jitter_deg,
        100.0 * worst.no_slip_share, worst.reached, worst.runs, 100.0 * worst.position_error_share,
        worst.heading_error_deg);
    std::fflush(stdout);
  }
  return 0;
}
