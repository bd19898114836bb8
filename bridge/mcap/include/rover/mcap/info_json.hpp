#pragma once
// `rover-bridge info --json`: a FileInfo (rover/mcap/info.hpp) as JSON, for scripts:
// the summary FormatInfo shows as text (times as *_ns, the chunks as chunk_count,
// compression by name with "none" for uncompressed chunks). Pure, like info.hpp.
#include <nlohmann/json.hpp>

#include "rover/mcap/info.hpp"

namespace rover::mcap {

[[nodiscard]] nlohmann::json InfoJson(const FileInfo& info);

}  // namespace rover::mcap
