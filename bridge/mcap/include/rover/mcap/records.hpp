#pragma once
// MCAP records (https://mcap.dev/spec, major version 0) as plain structs. Times are
// uint64 nanoseconds; for roverlink recordings the epoch is the Unix epoch (UTC).
#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rover::mcap {

using Timestamp = std::uint64_t;  ///< [ns]
using KeyValueMap = std::map<std::string, std::string>;

/// The 8 bytes that open and close every MCAP file: 0x89 "MCAP" '0' "\r\n".
inline constexpr std::array<std::uint8_t, 8> kMagic = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum class Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

enum class Compression { kNone, kZstd, kLz4 };

/// The spec's name of a compression: "", "zstd", "lz4".
[[nodiscard]] const char* CompressionName(Compression compression);
/// The compression of a name: the spec's ("", "zstd", "lz4") or the command line's
/// "none"; nullopt for any other.
[[nodiscard]] std::optional<Compression> CompressionFromName(std::string_view name);

struct Header {
  std::string profile;  ///< "" for roverlink's DDS recordings (omgidl + cdr, not the ros2 profile)
  std::string library;
};

struct Schema {
  std::uint16_t id = 0;  ///< 0 = let the writer assign one (0 is never a valid id in a file)
  std::string name;      ///< e.g. "rover::msg::VehicleState" (no leading "::")
  std::string encoding;  ///< e.g. "omgidl"; "" = no schema
  std::string data;      ///< the schema text (bytes)
};

struct Channel {
  std::uint16_t id = 0;         ///< with the writer: 0 = assign one
  std::uint16_t schema_id = 0;  ///< 0 = schema-less
  std::string topic;
  std::string message_encoding;  ///< e.g. "cdr"
  KeyValueMap metadata;          ///< e.g. the topic's QoS
};

/// A message as a view: data points into the caller's (writer) or reader's buffer.
struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  Timestamp log_time = 0;      ///< [ns] when it was recorded (receive time)
  Timestamp publish_time = 0;  ///< [ns] when it was published (source timestamp)
  const std::byte* data = nullptr;
  std::size_t data_size = 0;  ///< [bytes] (CDR payloads keep their 4-byte encapsulation header)
};

struct Metadata {
  std::string name;
  KeyValueMap metadata;
};

struct Attachment {
  Timestamp log_time = 0;
  Timestamp create_time = 0;
  std::string name;
  std::string media_type;
  std::vector<std::byte> data;
};

struct ChunkIndex {
  Timestamp message_start_time = 0;
  Timestamp message_end_time = 0;
  std::uint64_t chunk_start_offset = 0;  ///< [bytes from file start] of the Chunk record
  std::uint64_t chunk_length = 0;        ///< [bytes] whole record (opcode + length + content)
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;
  std::uint64_t message_index_length = 0;
  std::string compression;
  std::uint64_t compressed_size = 0;
  std::uint64_t uncompressed_size = 0;
};

struct AttachmentIndex {
  std::uint64_t offset = 0;
  std::uint64_t length = 0;
  Timestamp log_time = 0;
  Timestamp create_time = 0;
  std::uint64_t data_size = 0;
  std::string name;
  std::string media_type;
};

struct MetadataIndex {
  std::uint64_t offset = 0;
  std::uint64_t length = 0;
  std::string name;
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  Timestamp message_start_time = 0;  ///< 0 when there are no messages
  Timestamp message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

}  // namespace rover::mcap
