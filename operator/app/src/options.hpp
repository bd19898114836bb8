#pragma once
// rover-operator's command line: the config file first, then the flags that
// override it, then the checks; and the mission file named by --mission.
#include <optional>

#include "app_state.hpp"
#include "rover/input/mission.hpp"

namespace rover::op::app {

/// Fills *config and *options from the config file (--config) and then the
/// flags. Returns an exit code when the process should exit now (0 after
/// --help, 2 on a usage or configuration error, already reported on stderr),
/// nothing to carry on. Sets options->source.
[[nodiscard]] std::optional<int> ParseCommandLine(int argc, char** argv, OperatorConfig* config,
                                                  Options* options);

/// Reads and parses --mission FILE. kNotFound for a file that cannot be read; a
/// malformed mission's message has one line per bad line, each after the file's name
/// (both exit 2).
[[nodiscard]] Result<rover::input::Mission> LoadMission(const std::string& path);

}  // namespace rover::op::app
