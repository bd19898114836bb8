#pragma once
// The exit codes every roverlink executable returns (docs/ERRORS.md), apart from the
// command-line parsing (rover/common/cli_config.hpp) so that code which only reports a
// failure does not compile CLI11.
#include "rover/common/status.hpp"

namespace rover::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitRuntime = 1;
inline constexpr int kExitUsage = 2;

/// The exit code for a failure, the same in every executable (docs/ERRORS.md): 2 for
/// what the user must change (a bad value, a file that does not exist or does not
/// parse, credentials missing or invalid), 1 for the machine's failures: kUnavailable
/// (DDS, a device, a module that does not load), kIoError, and kInternal, which
/// includes running out of memory. A resource failure may pass on the next try, and
/// 2 would wrongly tell the user to change the configuration.
[[nodiscard]] inline int ExitCodeFor(const Status& status) {
  switch (status.code()) {
    case StatusCode::kOk: return kExitOk;
    case StatusCode::kInvalidArgument:
    case StatusCode::kNotFound:
    case StatusCode::kParseError:
    case StatusCode::kPermissionDenied: return kExitUsage;
    default: return kExitRuntime;
  }
}

}  // namespace rover::cli
