#pragma once
// Writing a file so that a reader never sees it half-written: the bytes go to
// "<path>.tmp", which is then renamed over <path> (atomic on one file system). For
// outputs that other programs pick up while the process runs (dashboard snapshots).
#include <cstdint>
#include <string>
#include <vector>

#include "rover/common/status.hpp"

namespace rover {

/// Writes `bytes` to `path` through "<path>.tmp". kIoError naming the file (the
/// temporary one when it cannot be written, the target when the rename fails); the
/// temporary file is removed on failure, and <path> keeps its previous content.
[[nodiscard]] Status WriteFileAtomically(const std::string& path, const std::vector<std::uint8_t>& bytes);

}  // namespace rover
