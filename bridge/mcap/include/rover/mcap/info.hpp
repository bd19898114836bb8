#pragma once
// What `rover-bridge info` shows: a pure summary of an opened file (as JSON:
// rover/mcap/info_json.hpp).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "rover/mcap/reader.hpp"

namespace rover::mcap {

struct ChannelInfo {
  std::uint16_t id = 0;
  std::string topic;
  std::string schema_name;      ///< "" when schema-less
  std::string schema_encoding;  ///< e.g. "omgidl"
  std::string message_encoding;
  std::uint64_t message_count = 0;
  double rate_hz = 0.0;  ///< message_count / file duration (0 when the duration is 0)
  KeyValueMap metadata;
};

struct CompressionInfo {
  std::uint64_t chunks = 0;
  std::uint64_t compressed_bytes = 0;
  std::uint64_t uncompressed_bytes = 0;
};

struct FileInfo {
  std::uint64_t file_size_bytes = 0;
  std::string profile;
  std::string library;
  bool complete = false;      ///< footer present
  bool used_summary = false;  ///< read through the summary (else scanned)
  /// Why a valid summary was completed by a scan of the data section ("" = it was not):
  /// every summary group is optional, so this is not damage.
  std::string scan_reason;
  std::uint64_t message_count = 0;
  Timestamp start_time = 0;  ///< [ns]
  Timestamp end_time = 0;    ///< [ns]
  double duration_s = 0.0;
  std::uint32_t schema_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  /// The metadata records (e.g. a recording's "roverlink.loss", a snapshot's triggers).
  std::vector<Metadata> metadata;
  std::vector<ChannelInfo> channels;                   ///< by channel id
  std::vector<ChunkIndex> chunks;                      ///< per-chunk compression and sizes
  std::map<std::string, CompressionInfo> compression;  ///< by compression name ("" = none)
  std::vector<std::string> warnings;
};

/// Gathers the summary of an opened reader (no message data is read).
[[nodiscard]] FileInfo Describe(const Reader& reader);

/// Human-readable text of an info, e.g.
///   duration: 10.000 s  messages: 100000  ...
///   rt/rover/state  rover::msg::VehicleState  500 msgs  50.0 Hz
[[nodiscard]] std::string FormatInfo(const FileInfo& info);

}  // namespace rover::mcap
