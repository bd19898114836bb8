// dashboard_sample <out.png> [mode]: renders the step-climb sample state.
#include <cstdio>
#include <fstream>
#include <string>

#include "rover/dashboard/renderer.hpp"
#include "rover/dashboard/snapshot.hpp"
#include "test_states.hpp"

int main(int argc, char** argv) {
  using namespace rover::dashboard;
  if (argc < 2) {
    std::fprintf(stderr, "usage: dashboard_sample <out.png> [nodata]\n");
    return 2;
  }
  History history;
  DashboardInput in = testing::StepClimbInput(history);
  if (argc > 2 && std::string(argv[2]) == "nodata") in = DashboardInput{};
  DashboardRenderer renderer;
  const auto png = EncodePng(renderer.Render(in));
  std::ofstream(argv[1], std::ios::binary)
      .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  for (const auto& f : renderer.no_data_fields()) std::printf("no data: %s\n", f.c_str());
  return png.empty() ? 1 : 0;
}
