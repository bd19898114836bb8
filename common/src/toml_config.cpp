#include "rover/common/toml_config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace rover::config {
namespace {
std::string Name(std::string_view prefix, std::string_view key) {
  return prefix.empty() ? std::string(key) : fmt::format("{}.{}", prefix, key);
}
}  // namespace

bool ReadDouble(const toml::table& table, std::string_view prefix, std::string_view key,
                double min, double max, double* out, std::string* error) {
  const toml::node* node = table.get(key);
  if (node == nullptr) return true;
  double value = 0.0;
  if (const auto* f = node->as_floating_point()) {
    value = f->get();
  } else if (const auto* i = node->as_integer()) {
    value = static_cast<double>(i->get());
  } else {
    *error = fmt::format("{}: expected a number", Name(prefix, key));
    return false;
  }
  if (!std::isfinite(value) || value < min || value > max) {
    *error = fmt::format("{}: must be in [{}, {}], got {}", Name(prefix, key), min, max, value);
    return false;
  }
  *out = value;
  return true;
}

bool ReadInt(const toml::table& table, std::string_view prefix, std::string_view key,
             long long min, long long max, long long* out, std::string* error) {
  const toml::node* node = table.get(key);
  if (node == nullptr) return true;
  const auto* i = node->as_integer();
  if (i == nullptr) {
    *error = fmt::format("{}: expected an integer", Name(prefix, key));
    return false;
  }
  const long long value = i->get();
  if (value < min || value > max) {
    *error = fmt::format("{}: must be in [{}, {}], got {}", Name(prefix, key), min, max, value);
    return false;
  }
  *out = value;
  return true;
}

bool ReadBool(const toml::table& table, std::string_view prefix, std::string_view key, bool* out,
              std::string* error) {
  const toml::node* node = table.get(key);
  if (node == nullptr) return true;
  const auto* b = node->as_boolean();
  if (b == nullptr) {
    *error = fmt::format("{}: expected true or false", Name(prefix, key));
    return false;
  }
  *out = b->get();
  return true;
}

bool ReadString(const toml::table& table, std::string_view prefix, std::string_view key,
                std::string* out, std::string* error) {
  const toml::node* node = table.get(key);
  if (node == nullptr) return true;
  const auto* s = node->as_string();
  if (s == nullptr) {
    *error = fmt::format("{}: expected a string", Name(prefix, key));
    return false;
  }
  *out = s->get();
  return true;
}

bool CheckKnownKeys(const toml::table& table, std::string_view prefix,
                    std::initializer_list<std::string_view> known, std::string* error) {
  for (const auto& [k, v] : table) {
    const std::string_view key = k.str();
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      *error = fmt::format("unknown key '{}' (known: {})", Name(prefix, key),
                           fmt::join(known, ", "));
      return false;
    }
  }
  return true;
}

bool ParseFile(const std::string& path, toml::table* out, std::string* error) {
  auto describe = [&](const toml::parse_error& err) {
    if (err.source().begin.line == 0) return fmt::format("{}: {}", path, err.description());
    return fmt::format("{}:{}:{}: {}", path, err.source().begin.line, err.source().begin.column,
                       err.description());
  };
#if TOML_EXCEPTIONS
  try {
    *out = toml::parse_file(path);
  } catch (const toml::parse_error& err) {
    *error = describe(err);
    return false;
  }
  return true;
#else
  toml::parse_result result = toml::parse_file(path);
  if (!result) {
    *error = describe(result.error());
    return false;
  }
  *out = std::move(result).table();
  return true;
#endif
}

}  // namespace rover::config
