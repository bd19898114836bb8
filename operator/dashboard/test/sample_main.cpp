// dashboard_sample <out.png> [mode]: renders the step-climb sample state;
// dashboard_sample --all <dir>: every test configuration to <dir>/<name>.png.
#include <cstdio>
#include <fstream>
#include <string>

#include "rover/dashboard/renderer.hpp"
#include "rover/dashboard/snapshot.hpp"
#include "test_states.hpp"

int main(int argc, char** argv) {
  using namespace rover::dashboard;
  if (argc < 2) {
    std::fprintf(stderr, "usage: dashboard_sample <out.png> [nodata|uncertain] | --all <dir>\n");
    return 2;
  }
  if (std::string(argv[1]) == "--all" && argc > 2) {
    History history;
    DashboardRenderer renderer;
    for (const auto& c : testing::AllConfigurations(history)) {
      const auto png = EncodePng(renderer.Render(c.input));
      std::ofstream(std::string(argv[2]) + "/" + c.name + ".png", std::ios::binary)
          .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
      if (png.empty()) return 1;
    }
    return 0;
  }
  History history;
  DashboardInput in = testing::StepClimbInput(history);
  if (argc > 2 && std::string(argv[2]) == "nodata") in = DashboardInput{};
  if (argc > 2 && std::string(argv[2]) == "uncertain") {
    // The degraded look: front pod slipping, wide gamma sigma, estimate uncertain.
    in.state.mode = Mode::kDegraded;
    in.state.mode_detail = "speed limited: uncertain estimate";
    in.state.confidence.estimate_uncertain = true;
    in.state.confidence.pod_slipping = {true, false, false};
    in.state.confidence.pod_slip_mps = {0.21, 0.01, -0.02};
    in.state.confidence.gamma_sigma_rad = {0.25, 0.05, 0.02};
  }
  DashboardRenderer renderer;
  const auto png = EncodePng(renderer.Render(in));
  std::ofstream(argv[1], std::ios::binary)
      .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  for (const auto& f : renderer.no_data_fields()) std::printf("no data: %s\n", f.c_str());
  return png.empty() ? 1 : 0;
}
