#include "rover/idl/schemas.hpp"

#include <algorithm>
#include <cctype>

namespace rover::idl {
namespace {

// Splits IDL text into identifier and punctuation tokens, dropping // and /* */
// comments and string literals (annotations' arguments are not scopes).
std::vector<std::string> Tokenize(std::string_view text) {
  std::vector<std::string> tokens;
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '/' && i + 1 < text.size() && text[i + 1] == '/') {
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (c == '/' && i + 1 < text.size() && text[i + 1] == '*') {
      const std::size_t end = text.find("*/", i + 2);
      i = end == std::string_view::npos ? text.size() : end + 2;
    } else if (c == '"') {
      ++i;
      while (i < text.size() && text[i] != '"') i += (text[i] == '\\') ? 2 : 1;
      ++i;
    } else if (std::isalnum(static_cast<unsigned char>(c)) || c == '_') {
      const std::size_t start = i;
      while (i < text.size() && (std::isalnum(static_cast<unsigned char>(text[i])) || text[i] == '_')) {
        ++i;
      }
      tokens.emplace_back(text.substr(start, i - start));
    } else if (c == '{' || c == '}' || c == ';') {
      tokens.emplace_back(1, c);
      ++i;
    } else {
      ++i;
    }
  }
  return tokens;
}

}  // namespace

std::vector<std::string> StructNamesInIdl(std::string_view idl_text) {
  const std::vector<std::string> tokens = Tokenize(idl_text);
  std::vector<std::string> names;
  // Scope stack: each '{' pushes the module/struct name that opened it (or "").
  std::vector<std::string> scope;
  std::vector<bool> is_module;
  std::string pending;
  bool pending_is_module = false;
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    const std::string& t = tokens[i];
    if ((t == "module" || t == "struct") && i + 1 < tokens.size()) {
      pending = tokens[i + 1];
      pending_is_module = (t == "module");
      if (t == "struct" && i + 2 < tokens.size() && tokens[i + 2] == "{") {
        std::string full;
        for (std::size_t k = 0; k < scope.size(); ++k) {
          if (is_module[k]) full += scope[k] + "::";
        }
        names.push_back(full + pending);
      }
      ++i;
    } else if (t == "{") {
      scope.push_back(pending);
      is_module.push_back(pending_is_module);
      pending.clear();
      pending_is_module = false;
    } else if (t == "}") {
      if (!scope.empty()) {
        scope.pop_back();
        is_module.pop_back();
      }
    }
  }
  return names;
}

std::optional<Schema> SchemaForType(std::string_view type_name) {
  if (type_name.substr(0, 2) == "::") type_name.remove_prefix(2);
  for (std::size_t f = 0; f < detail::kEmbeddedIdlCount; ++f) {
    const auto& file = detail::kEmbeddedIdl[f];
    const auto names = StructNamesInIdl(file.text);
    if (std::find(names.begin(), names.end(), type_name) != names.end()) {
      return Schema{std::string(type_name), "omgidl", file.text, file.file_name};
    }
  }
  return std::nullopt;
}

std::vector<std::string> KnownTypeNames() {
  std::vector<std::string> all;
  for (std::size_t f = 0; f < detail::kEmbeddedIdlCount; ++f) {
    auto names = StructNamesInIdl(detail::kEmbeddedIdl[f].text);
    all.insert(all.end(), names.begin(), names.end());
  }
  return all;
}

}  // namespace rover::idl
