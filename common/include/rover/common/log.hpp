#pragma once
// The project's one logger: a thin wrapper over spdlog so that call sites do not
// depend on spdlog's API and every process formats the same way.
//
//   ROVER_LOG_INFO("vehicle {} up at {} Hz", id, rate_hz);
//
// Debug and trace calls compile to nothing in release builds (NDEBUG) unless
// ROVER_LOG_KEEP_DEBUG is defined, so they cost nothing in the control loop.
#include <spdlog/spdlog.h>

#include <string>
#include <string_view>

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
#if defined(NDEBUG) && !defined(ROVER_LOG_KEEP_DEBUG)
#define ROVER_LOG_DEBUG(...) (void)0
#define ROVER_LOG_TRACE(...) (void)0
#else
#define ROVER_LOG_DEBUG(...) SPDLOG_DEBUG(__VA_ARGS__)
#define ROVER_LOG_TRACE(...) SPDLOG_TRACE(__VA_ARGS__)
#endif
