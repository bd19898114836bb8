#include "rover/common/log.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

#include <memory>

namespace rover::log {
namespace {
spdlog::level::level_enum ToSpd(Level level) {
  switch (level) {
    case Level::kTrace: return spdlog::level::trace;
    case Level::kDebug: return spdlog::level::debug;
    case Level::kInfo: return spdlog::level::info;
    case Level::kWarn: return spdlog::level::warn;
    case Level::kError: return spdlog::level::err;
    case Level::kOff: return spdlog::level::off;
  }
  return spdlog::level::info;
}
}  // namespace

void Init(std::string_view process_name, Level level) {
  auto logger = spdlog::stderr_color_mt(std::string(process_name));
  // ISO-8601 UTC-ish local time with milliseconds, process name, level, message.
  logger->set_pattern("%Y-%m-%dT%H:%M:%S.%e [%n] %^%l%$ %v");
  spdlog::set_default_logger(std::move(logger));
  SetLevel(level);
}

bool ParseLevel(std::string_view text, Level* level) {
  struct Entry {
    std::string_view name;
    Level level;
  };
  static constexpr Entry kEntries[] = {{"trace", Level::kTrace}, {"debug", Level::kDebug},
                                       {"info", Level::kInfo},   {"warn", Level::kWarn},
                                       {"error", Level::kError}, {"off", Level::kOff}};
  for (const auto& e : kEntries) {
    if (e.name == text) {
      *level = e.level;
      return true;
    }
  }
  return false;
}

void SetLevel(Level level) {
  spdlog::set_level(ToSpd(level));
  spdlog::flush_on(spdlog::level::warn);
}

}  // namespace rover::log
