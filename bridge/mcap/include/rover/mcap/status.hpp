#pragma once
// MCAP I/O uses the project's one error convention (rover/common/status.hpp): expected
// failures (missing files, truncated or corrupt recordings) are values, never
// exceptions, because the reader is fed untrusted bytes.
#include "rover/common/status.hpp"

namespace rover::mcap {

using ::rover::Result;
using ::rover::Status;
using ::rover::StatusCode;
using ::rover::StatusCodeName;

}  // namespace rover::mcap
