#include "rover/common/toml_config.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "rover/common/format.hpp"

namespace rover::config {
namespace {
std::string Name(std::string_view prefix, std::string_view key) {
  return prefix.empty() ? std::string(key) : fmt::format("{}.{}", prefix, key);
}

Status Invalid(std::string message) { return Status(StatusCode::kInvalidArgument, std::move(message)); }

std::string Describe(const toml::node& node) {
  std::ostringstream os;
  node.visit([&os](const auto& n) { os << n; });
  return os.str();
}

// A number (integer or float, not a boolean) at `key`; nullopt-like false when absent.
Status Number(const toml::table& table, std::string_view prefix, std::string_view key, bool* present,
              double* value) {
  *present = false;
  const toml::node* node = table.get(key);
  if (node == nullptr) return Status::Ok();
  if (const auto* f = node->as_floating_point()) {
    *value = f->get();
  } else if (const auto* i = node->as_integer()) {
    *value = static_cast<double>(i->get());
  } else {
    return Invalid(fmt::format("{}: expected a number, got {}", Name(prefix, key), Describe(*node)));
  }
  *present = true;
  return Status::Ok();
}
}  // namespace

Status ReadDouble(const toml::table& table, std::string_view prefix, std::string_view key, double min,
                  double max, double* out) {
  bool present = false;
  double value = 0.0;
  ROVER_RETURN_IF_ERROR(Number(table, prefix, key, &present, &value));
  if (!present) return Status::Ok();
  if (!std::isfinite(value) || value < min || value > max) {
    return Invalid(fmt::format("{}: must be in [{}, {}], got {}", Name(prefix, key), min, max, value));
  }
  *out = value;
  return Status::Ok();
}

Status ReadPositive(const toml::table& table, std::string_view prefix, std::string_view key, double* out) {
  bool present = false;
  double value = 0.0;
  ROVER_RETURN_IF_ERROR(Number(table, prefix, key, &present, &value));
  if (!present) return Status::Ok();
  if (!std::isfinite(value) || !(value > 0.0)) {
    return Invalid(fmt::format("{}: must be finite and > 0, got {}", Name(prefix, key), value));
  }
  *out = value;
  return Status::Ok();
}

Status ReadNonNegative(const toml::table& table, std::string_view prefix, std::string_view key, double* out) {
  bool present = false;
  double value = 0.0;
  ROVER_RETURN_IF_ERROR(Number(table, prefix, key, &present, &value));
  if (!present) return Status::Ok();
  if (!std::isfinite(value) || !(value >= 0.0)) {
    return Invalid(fmt::format("{}: must be finite and >= 0, got {}", Name(prefix, key), value));
  }
  *out = value;
  return Status::Ok();
}

Status ReadVector3(const toml::table& table, std::string_view prefix, std::string_view key,
                   std::array<double, 3>* out) {
  const toml::node* node = table.get(key);
  if (node == nullptr) return Status::Ok();
  const toml::array* arr = node->as_array();
  if (arr == nullptr || arr->size() != 3) {
    return Invalid(fmt::format("{}: expected an array of 3 numbers [x, y, z], got {}", Name(prefix, key),
                               Describe(*node)));
  }
  std::array<double, 3> v{};
  for (std::size_t i = 0; i < 3; ++i) {
    const toml::node& e = *arr->get(i);
    const std::optional<double> x = e.value<double>();
    if (!x || e.is_boolean() || !std::isfinite(*x)) {
      return Invalid(
          fmt::format("{}[{}]: expected a finite number, got {}", Name(prefix, key), i, Describe(e)));
    }
    v[i] = *x;
  }
  *out = v;
  return Status::Ok();
}

Status ReadInt(const toml::table& table, std::string_view prefix, std::string_view key, long long min,
               long long max, long long* out) {
  const toml::node* node = table.get(key);
  if (node == nullptr) return Status::Ok();
  const auto* i = node->as_integer();
  if (i == nullptr) return Invalid(fmt::format("{}: expected an integer", Name(prefix, key)));
  const long long value = i->get();
  if (value < min || value > max) {
    return Invalid(fmt::format("{}: must be in [{}, {}], got {}", Name(prefix, key), min, max, value));
  }
  *out = value;
  return Status::Ok();
}

Status ReadBool(const toml::table& table, std::string_view prefix, std::string_view key, bool* out) {
  const toml::node* node = table.get(key);
  if (node == nullptr) return Status::Ok();
  const auto* b = node->as_boolean();
  if (b == nullptr) return Invalid(fmt::format("{}: expected true or false", Name(prefix, key)));
  *out = b->get();
  return Status::Ok();
}

Status ReadString(const toml::table& table, std::string_view prefix, std::string_view key, std::string* out) {
  const toml::node* node = table.get(key);
  if (node == nullptr) return Status::Ok();
  const auto* s = node->as_string();
  if (s == nullptr) return Invalid(fmt::format("{}: expected a string", Name(prefix, key)));
  *out = s->get();
  return Status::Ok();
}

Status CheckKnownKeys(const toml::table& table, std::string_view prefix,
                      std::initializer_list<std::string_view> known) {
  for (const auto& [k, v] : table) {
    const std::string_view key = k.str();
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      return Invalid(fmt::format("unknown key '{}' (known: {})", Name(prefix, key), fmt::join(known, ", ")));
    }
  }
  return Status::Ok();
}

Result<toml::table> ParseFile(const std::string& path) {
  auto describe = [&](const toml::parse_error& err) {
    const StatusCode code = err.source().begin.line == 0 ? StatusCode::kNotFound : StatusCode::kParseError;
    if (err.source().begin.line == 0) return Status(code, fmt::format("{}: {}", path, err.description()));
    return Status(code, fmt::format("{}:{}:{}: {}", path, err.source().begin.line, err.source().begin.column,
                                    err.description()));
  };
#if TOML_EXCEPTIONS
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& err) {
    return describe(err);
  }
#else
  toml::parse_result result = toml::parse_file(path);
  if (!result) return describe(result.error());
  return std::move(result).table();
#endif
}

}  // namespace rover::config
