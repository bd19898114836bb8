// rover-link-emulator: one host's egress over an emulated radio or Wi-Fi link, for
// multi-host tests (docs/LINKS.md). Run inside the host's network namespace:
//   ip netns exec H rover-link-emulator --profile radio --interface eth0 --seed 7
// "link: ready" once in place; SIGUSR1 cuts the link, SIGUSR2 restores it; SIGINT or
// SIGTERM removes everything and prints the counters.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <optional>
#include <string>
#include <utility>

#include "emulator.hpp"
#include "link_profile.hpp"
#include "rover/common/cli_config.hpp"

namespace {

using rover::link::ProfileOverrides;

void AddFigure(CLI::App& app, const char* flag, std::optional<double>* to, const char* help) {
  app.add_option_function<double>(
      flag, [to](double v) { *to = v; }, help);
}

}  // namespace

int main(int argc, char** argv) {
  rover::link::BlockRunSignals();
  std::string profile_names;
  for (const std::string& n : rover::link::ProfileNames())
    profile_names += (profile_names.empty() ? "" : ", ") + n;
  CLI::App app{
      "Emulates this host's egress over a radio link: tbf for the rate, NFQUEUE for delay, jitter, "
      "loss and cuts (docs/LINKS.md). SIGUSR1 cuts the link, SIGUSR2 restores it.",
      "rover-link-emulator"};
  std::string profile = "radio";
  rover::link::EmulatorOptions options;
  ProfileOverrides o;
  app.add_option("--profile", profile, "the link's figures: " + profile_names)->capture_default_str();
  app.add_option("--interface", options.interface, "the interface whose egress is emulated")
      ->capture_default_str();
  app.add_option("--seed", options.seed, "seed of the loss and jitter draws")->capture_default_str();
  app.add_option("--queue-num", options.queue_num,
                 "the NFQUEUE queue number (one per emulator in a namespace)")
      ->capture_default_str();
  AddFigure(app, "--rate-kbit", &o.rate_kbit, "rate [kbit/s] instead of the profile's");
  AddFigure(app, "--delay-ms", &o.delay_ms, "one-way delay [ms] instead of the profile's");
  AddFigure(app, "--jitter-ms", &o.jitter_ms, "jitter [ms]: the delay is uniform in delay ± jitter");
  AddFigure(app, "--loss", &o.loss, "loss probability in [0, 1] instead of the profile's");
  AddFigure(app, "--cut-after", &o.cut_after_s, "[s] after ready, a scheduled cut starts (default 0)");
  AddFigure(app, "--cut-for", &o.cut_for_s, "[s] the scheduled cut lasts (profile cut: 5)");
  if (const auto code = rover::cli::ParseFlags(app, argc, argv)) return *code;
  rover::Result<rover::link::LinkProfile> made = rover::link::MakeProfile(profile, o);
  if (!made.ok()) {
    std::fprintf(stderr, "rover-link-emulator: %s\n", made.status().message().c_str());
    return rover::cli::kExitUsage;
  }
  options.profile = std::move(made).value();
  return rover::link::RunEmulator(options);
}
