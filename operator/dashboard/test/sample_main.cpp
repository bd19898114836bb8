// dashboard_sample <out.png> [name]: renders one test configuration (default sample);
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
    std::fprintf(stderr, "usage: dashboard_sample <out.png> [configuration name] | --all <dir>\n");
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
  // The named configuration from the tests' list (default "sample").
  History history;
  const std::string wanted = argc > 2 ? argv[2] : "sample";
  const auto configurations = testing::AllConfigurations(history);
  const testing::NamedInput* chosen = nullptr;
  for (const auto& c : configurations)
    if (c.name == wanted) chosen = &c;
  if (chosen == nullptr) {
    std::fprintf(stderr, "dashboard_sample: unknown configuration '%s'; known:", wanted.c_str());
    for (const auto& c : configurations) std::fprintf(stderr, " %s", c.name.c_str());
    std::fprintf(stderr, "\n");
    return 2;
  }
  const DashboardInput& in = chosen->input;
  DashboardRenderer renderer;
  const auto png = EncodePng(renderer.Render(in));
  std::ofstream(argv[1], std::ios::binary)
      .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  for (const auto& f : renderer.no_data_fields()) std::printf("no data: %s\n", f.c_str());
  return png.empty() ? 1 : 0;
}
