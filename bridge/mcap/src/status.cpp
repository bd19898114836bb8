#include "rover/mcap/records.hpp"
#include "rover/mcap/status.hpp"

namespace rover::mcap {

const char* StatusCodeName(StatusCode code) {
  switch (code) {
    case StatusCode::kOk: return "ok";
    case StatusCode::kIoError: return "i/o error";
    case StatusCode::kInvalidArgument: return "invalid argument";
    case StatusCode::kBadMagic: return "not an MCAP file";
    case StatusCode::kTruncated: return "truncated";
    case StatusCode::kMalformed: return "malformed";
    case StatusCode::kCrcMismatch: return "crc mismatch";
    case StatusCode::kDecompressError: return "decompression error";
    case StatusCode::kUnsupported: return "unsupported";
  }
  return "unknown";
}

std::string Status::ToString() const {
  if (ok()) return "ok";
  return std::string(StatusCodeName(code_)) + ": " + message_;
}

const char* CompressionName(Compression compression) {
  switch (compression) {
    case Compression::kNone: return "";
    case Compression::kZstd: return "zstd";
    case Compression::kLz4: return "lz4";
  }
  return "";
}

}  // namespace rover::mcap
