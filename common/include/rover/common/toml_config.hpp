#pragma once
// Helpers for the processes' TOML config files: typed reads with range checks and
// errors that name the key ("loop.rate_hz: must be in [1, 1000], got 0"), and a
// check that every key in a table is known, so a typo is an error instead of a
// silently ignored setting. Every reader leaves *out unchanged when the key is
// absent, and returns a kInvalidArgument Status naming the key on a bad value
// (docs/ERRORS.md).
#include <toml++/toml.h>

#include <array>
#include <initializer_list>
#include <string>
#include <string_view>

#include "rover/common/status.hpp"

namespace rover::config {

/// An optional number (integer or float) in [min, max].
[[nodiscard]] Status ReadDouble(const toml::table& table, std::string_view prefix, std::string_view key,
                                double min, double max, double* out);
/// An optional finite number > 0 ("must be finite and > 0, got -0.1").
[[nodiscard]] Status ReadPositive(const toml::table& table, std::string_view prefix, std::string_view key,
                                  double* out);
/// An optional finite number >= 0.
[[nodiscard]] Status ReadNonNegative(const toml::table& table, std::string_view prefix, std::string_view key,
                                     double* out);
/// An optional array of exactly three finite numbers.
[[nodiscard]] Status ReadVector3(const toml::table& table, std::string_view prefix, std::string_view key,
                                 std::array<double, 3>* out);
[[nodiscard]] Status ReadInt(const toml::table& table, std::string_view prefix, std::string_view key,
                             long long min, long long max, long long* out);
[[nodiscard]] Status ReadBool(const toml::table& table, std::string_view prefix, std::string_view key,
                              bool* out);
[[nodiscard]] Status ReadString(const toml::table& table, std::string_view prefix, std::string_view key,
                                std::string* out);

/// An error naming the first key of `table` not in `known`.
[[nodiscard]] Status CheckKnownKeys(const toml::table& table, std::string_view prefix,
                                    std::initializer_list<std::string_view> known);

/// Parses a TOML file; a kParseError "file:line:col: message" (kNotFound for a missing
/// file, "file: message").
[[nodiscard]] Result<toml::table> ParseFile(const std::string& path);

}  // namespace rover::config
