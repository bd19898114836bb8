#include "rover/record/topic_filter.hpp"

#include <algorithm>

namespace rover::record {

bool WildcardMatch(std::string_view pattern, std::string_view text) {
  // Iterative glob with one backtrack point (the last '*'): linear in practice, no
  // recursion for adversarial patterns.
  std::size_t p = 0;
  std::size_t t = 0;
  std::size_t star = std::string_view::npos;
  std::size_t star_t = 0;
  while (t < text.size()) {
    if (p < pattern.size() && (pattern[p] == '?' || pattern[p] == text[t])) {
      ++p;
      ++t;
    } else if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      star_t = t;
    } else if (star != std::string_view::npos) {
      p = star + 1;
      t = ++star_t;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

bool TopicFilter::Accepts(std::string_view topic) const {
  const auto matches = [topic](const std::string& pattern) { return WildcardMatch(pattern, topic); };
  if (std::any_of(deny_.begin(), deny_.end(), matches)) return false;
  return allow_.empty() || std::any_of(allow_.begin(), allow_.end(), matches);
}

}  // namespace rover::record
