#pragma once
// The project's one logger: a thin wrapper over spdlog so that call sites do not
// depend on spdlog's API and every process formats the same way.
//
//   ROVER_LOG_INFO("vehicle {} up at {} Hz", id, rate_hz);
//
// Every level is compiled in (the build defines SPDLOG_ACTIVE_LEVEL=SPDLOG_LEVEL_TRACE
// for the project's targets) and chosen at run time (--log-level): a debug or trace
// call below the runtime level costs one level comparison, and its arguments are not
// evaluated, so they may stay in the control loop.
#ifndef SPDLOG_ACTIVE_LEVEL
#define SPDLOG_ACTIVE_LEVEL SPDLOG_LEVEL_TRACE
#endif
#include <spdlog/spdlog.h>

#include <string>
#include <string_view>

#include "rover/common/format.hpp"  // before any log call: fmt's engine from libfmt

namespace rover::log {

enum class Level { kTrace, kDebug, kInfo, kWarn, kError, kOff };

/// Configures the default logger once per process: name shown in every line,
/// and level. Logs go to stderr so that stdout stays machine-readable (JSON).
void Init(std::string_view process_name, Level level = Level::kInfo);

/// Parses "trace|debug|info|warn|error|off"; returns false on anything else.
[[nodiscard]] bool ParseLevel(std::string_view text, Level* level);

void SetLevel(Level level);

}  // namespace rover::log

#define ROVER_LOG_INFO(...) SPDLOG_INFO(__VA_ARGS__)
#define ROVER_LOG_WARN(...) SPDLOG_WARN(__VA_ARGS__)
#define ROVER_LOG_ERROR(...) SPDLOG_ERROR(__VA_ARGS__)
// The level test comes first so that a disabled call does not evaluate its arguments.
#define ROVER_LOG_DEBUG(...)                                                  \
  do {                                                                        \
    if (::spdlog::default_logger_raw()->should_log(::spdlog::level::debug)) { \
      SPDLOG_DEBUG(__VA_ARGS__);                                              \
    }                                                                         \
  } while (false)
#define ROVER_LOG_TRACE(...)                                                  \
  do {                                                                        \
    if (::spdlog::default_logger_raw()->should_log(::spdlog::level::trace)) { \
      SPDLOG_TRACE(__VA_ARGS__);                                              \
    }                                                                         \
  } while (false)
