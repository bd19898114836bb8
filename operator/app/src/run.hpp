#pragma once
// rover-operator's two ways to run: the command loop with the dashboard, and
// the one-shot --estop / --clear-estop.
#include <optional>

#include "app_state.hpp"
#include "rover/input/mission.hpp"

namespace rover::op::app {

/// The source in options.source published on rt/rover/cmd until it quits or
/// a signal arrives; returns the exit code.
[[nodiscard]] int Run(const OperatorConfig& config, const Options& options,
                      std::optional<rover::input::Mission> mission);

/// --estop / --clear-estop: one new sample, then wait until a reader (the
/// vehicle) matched and acknowledged it. Returns the exit code.
[[nodiscard]] int RunEstopOnce(const OperatorConfig& config, const Options& options, bool engage);

}  // namespace rover::op::app
