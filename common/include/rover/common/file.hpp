#pragma once
// Whole-file reads and atomic writes: the one home for both (every library and app
// reads and writes files through these).
#include <sys/types.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "rover/common/status.hpp"

namespace rover {

/// The file's bytes. kNotFound when it does not exist ("<path>: missing (No such
/// file or directory)"), kIoError when it cannot be read ("<path>: unreadable (...)").
[[nodiscard]] Result<std::string> ReadFile(const std::string& path);

/// Writes `bytes` to `path` so that a reader never sees it half-written: they go to
/// "<path>.tmp" (created with `mode`, applied before any byte is written, whatever
/// the umask, so a private key is never readable by others), are flushed to disk
/// (fsync), and the file is renamed over <path> (atomic on one file system).
/// kIoError naming the file (the temporary one when it cannot be written, the
/// target when the rename fails); the temporary file is removed on failure, and
/// <path> keeps its previous content.
[[nodiscard]] Status WriteFileAtomically(const std::string& path, std::string_view bytes, mode_t mode = 0644);
[[nodiscard]] Status WriteFileAtomically(const std::string& path, const std::vector<std::uint8_t>& bytes,
                                         mode_t mode = 0644);

}  // namespace rover
