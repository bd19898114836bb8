#pragma once
// Helpers for the processes' TOML config files: typed reads with range checks and
// errors that name the key ("loop.rate_hz: must be in [1, 1000], got 0"), and a
// check that every key in a table is known, so a typo is an error instead of a
// silently ignored setting.
#include <toml++/toml.h>

#include <initializer_list>
#include <string>
#include <string_view>

namespace rover::config {

/// Reads an optional number (integer or float) at `key` of `table` into *out
/// when present. False with *error on a wrong type or a value outside [min, max].
[[nodiscard]] bool ReadDouble(const toml::table& table, std::string_view prefix,
                              std::string_view key, double min, double max, double* out,
                              std::string* error);
[[nodiscard]] bool ReadInt(const toml::table& table, std::string_view prefix, std::string_view key,
                           long long min, long long max, long long* out, std::string* error);
[[nodiscard]] bool ReadBool(const toml::table& table, std::string_view prefix, std::string_view key,
                            bool* out, std::string* error);
[[nodiscard]] bool ReadString(const toml::table& table, std::string_view prefix,
                              std::string_view key, std::string* out, std::string* error);

/// False with *error naming the first key of `table` not in `known`.
[[nodiscard]] bool CheckKnownKeys(const toml::table& table, std::string_view prefix,
                                  std::initializer_list<std::string_view> known,
                                  std::string* error);

/// Parses a TOML file; false with a "file:line:col: message" error.
[[nodiscard]] bool ParseFile(const std::string& path, toml::table* out, std::string* error);

}  // namespace rover::config
