// Teleop over an emulated radio link (tests/link/teleop_run.hpp, docs/LINKS.md; root):
// the step mission on step40 over the `radio` profile (500 kbit/s, 150 ms +- 30 ms one
// way, 5 % loss) with the operator on the decimated state stream, in three cases:
//  - no dashboard frames;
//  - frames (2 Hz JPEG to a recorder across the link) under the operator's bulk cap;
//  - the same frames without the cap (each frame one 40-60 kB sample, IP-fragmented).
// Per case and run: command -> wheels p50 / p99 / max (from the vehicle host's
// recording: a command's stamp to the first state naming it or a newer one), as a
// ratio to the emulated one-way delay; the operator's own one-way, RTT and state-loss
// figures; progress; the emulators' packet counts. Prints markdown. Not a test.
//
//   link_bench --bin-dir build/bin --mission missions/step_climb.mission [--runs 3]
//              [--bulk-limit 150] [--domain 231]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "harness.hpp"
#include "teleop_run.hpp"

namespace {

using rover::testing::TeleopRunOptions;
using rover::testing::TeleopRunResult;

constexpr double kOneWayS = 0.150;

struct Case {
  std::string name;
  std::vector<std::string> operator_args;
};

void PrintRow(const Case& c, int run, const TeleopRunResult& r) {
  if (!r.error.empty() || r.operator_exit != 0) {
    std::printf("| %s | %d | failed: %s (operator exit %d) | | | | | | | |\n", c.name.c_str(), run,
                r.error.c_str(), r.operator_exit);
    std::fprintf(stderr, "%s\n", r.logs.c_str());
    return;
  }
  const auto p = rover::bench::Summarise(r.command_to_wheel_s);
  unsigned long long passed = 0, lost = 0;
  double max_late_ms = 0.0;
  for (const auto& counts : r.link_counts) {
    passed += counts.passed;
    lost += counts.lost;
    max_late_ms = std::max(max_late_ms, counts.max_late_ms);
  }
  std::printf(
      "| %s | %d | %.0f / %.0f / %.0f | %.2f / %.2f | %.0f | %.0f | %.1f | %.2f | %llu / %llu | %.1f |\n",
      c.name.c_str(), run, p.p50 * 1e3, p.p99 * 1e3, p.max * 1e3, p.p50 / kOneWayS, p.p99 / kOneWayS,
      r.operator_one_way_s * 1e3, r.operator_rtt_s * 1e3, r.operator_state_loss * 1e2,
      r.recording.states.empty() ? 0.0 : r.recording.states.back().x_m, passed, lost, max_late_ms);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Teleop over an emulated radio link: command -> wheels with and without dashboard frames",
               "link_bench"};
  std::string bin_dir = "build/bin";
  std::string mission = "missions/step_climb.mission";
  std::string out_dir = "/tmp/link_bench";
  int runs = 3;
  int domain = 231;
  std::string bulk_limit = "150";
  app.add_option("--bin-dir", bin_dir);
  app.add_option("--mission", mission);
  app.add_option("--out-dir", out_dir);
  app.add_option("--runs", runs)->check(CLI::Range(1, 50));
  app.add_option("--domain", domain)->check(CLI::Range(0, 232));
  app.add_option("--bulk-limit", bulk_limit, "the operator's cap of the frames [kbit/s]");
  CLI11_PARSE(app, argc, argv);
  if (const std::string why = rover::testing::EmulatedLink::Unavailable(); !why.empty()) {
    std::fprintf(stderr, "link_bench: %s\n", why.c_str());
    return 1;
  }
  const std::vector<Case> cases = {
      {"no frames", {}},
      {"frames, capped at " + bulk_limit + " kbit/s", {"--publish-frames", "2", "--bulk-limit", bulk_limit}},
      {"frames, no cap", {"--publish-frames", "2"}},
  };
  std::printf(
      "| case | run | command -> wheels p50 / p99 / max [ms] | p50 / p99 per one-way delay | operator "
      "one-way "
      "[ms] | operator RTT [ms] | state loss [%%] | x at the end [m] | packets passed / lost | emulator "
      "late, max [ms] |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Case& c : cases) {
    for (int run = 1; run <= runs; ++run) {
      TeleopRunOptions o;
      o.vehicle_bin = bin_dir + "/rover-vehicle";
      o.operator_bin = bin_dir + "/rover-operator";
      o.bridge_bin = bin_dir + "/rover-bridge";
      o.domain = domain;
      o.out_dir =
          std::filesystem::path(out_dir) / (std::to_string(&c - cases.data()) + "_" + std::to_string(run));
      std::filesystem::remove_all(o.out_dir);
      std::filesystem::create_directories(o.out_dir);
      o.link = rover::testing::LinkOptions("radio");
      o.link.seed = static_cast<std::uint64_t>(run);
      o.mission = mission;
      o.vehicle_args = {"--course", "step40"};
      o.operator_args = c.operator_args;
      PrintRow(c, run, rover::testing::RunTeleopOverLink(o));
    }
  }
  return 0;
}
