#pragma once
// Which topics the recorder / player take: an allow list and a deny list of
// patterns with the wildcard `*` (any run of characters, '/' included) and `?`
// (one character). Pure, no DDS.
#include <string>
#include <string_view>
#include <vector>

namespace rover::record {

/// Glob match of the whole text: "rt/rover/*" matches "rt/rover/state".
[[nodiscard]] bool WildcardMatch(std::string_view pattern, std::string_view text);

class TopicFilter {
 public:
  TopicFilter() = default;
  /// allow empty = every topic; deny wins over allow.
  TopicFilter(std::vector<std::string> allow, std::vector<std::string> deny)
      : allow_(std::move(allow)), deny_(std::move(deny)) {}
  [[nodiscard]] bool Accepts(std::string_view topic) const;

 private:
  std::vector<std::string> allow_;
  std::vector<std::string> deny_;
};

}  // namespace rover::record
