#pragma once
// Running a shell command to completion from a test (the Node readers, check_urdf).
#include <string>

namespace rover::testing {

struct CommandResult {
  int exit_code = -1;  ///< the command's exit status; -1 if it did not run or was killed
  std::string output;  ///< its stdout (add 2>&1 to the command for stderr too)
};

/// Runs `command` with /bin/sh and reads its stdout to the end.
CommandResult RunCommand(const std::string& command);

}  // namespace rover::testing
