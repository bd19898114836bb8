#pragma once
// fmt, as every roverlink source includes it (directly, or through rover/common/log.hpp).
//
// fmt 9 defines its formatting engine (detail::vformat_to<char> and, beneath it, the
// integer and floating-point writers) in its header, so every source that formats or
// logs would compile its own copy, a large share of its compile time (docs/BENCHMARKS.md
// "Build and test time"). The shared libfmt already exports that instantiation;
// declaring it extern here makes every source link to the library's copy instead.
// Formatting is unchanged: the same template, compiled once, in the library.
#include <fmt/format.h>

FMT_BEGIN_NAMESPACE
namespace detail {
extern template FMT_API void vformat_to<char>(buffer<char>& buf, basic_string_view<char> fmt,
                                              basic_format_args<FMT_BUFFER_CONTEXT(char)> args,
                                              locale_ref loc);
}  // namespace detail
FMT_END_NAMESPACE
