#pragma once
// MCAP reader for untrusted files. Open() takes the fast path through the summary when
// the footer, summary and its CRC check out, and otherwise scans the file record by
// record (an unfinished recording, a damaged summary). Nothing here throws on bad input
// or allocates more than the file could hold (and ReaderOptions caps that): problems are
// Status values and warnings().
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "rover/mcap/io.hpp"
#include "rover/mcap/records.hpp"
#include "rover/mcap/status.hpp"

namespace rover::mcap {

struct ReaderOptions {
  /// Ignore the summary and scan the data section (what Recover() does).
  bool force_scan = false;
  /// [bytes] cap on one record or decompressed chunk; larger ones are malformed.
  std::uint64_t max_record_bytes = std::uint64_t{1} << 30;
  /// Check each chunk's uncompressed CRC when it is read.
  bool verify_chunk_crcs = true;
};

struct ReadMessagesOptions {
  /// Only these topics; empty = all.
  std::set<std::string> topics;
  /// [ns] inclusive log_time range.
  Timestamp start_time = 0;
  Timestamp end_time = ~Timestamp{0};
  /// Skip chunks that fail (CRC, decompression, framing) and go on, instead of
  /// stopping with their error.
  bool skip_corrupt_chunks = false;
};

/// A message handed to the callback; data is valid only during the call.
struct MessageView {
  const Message& message;
  const Channel& channel;
  const Schema* schema;  ///< nullptr for a schema-less channel
};

struct ReadMessagesStats {
  std::uint64_t messages = 0;        ///< delivered to the callback
  std::uint64_t chunks_read = 0;
  std::uint64_t chunks_skipped = 0;  ///< corrupt ones, with skip_corrupt_chunks
  std::vector<std::string> errors;   ///< why each skipped chunk was skipped
};

/// Return false to stop reading.
using MessageCallback = std::function<bool(const MessageView&)>;

class Reader {
 public:
  /// Opens and indexes the file. Fails only if it is not MCAP at all (or unreadable);
  /// a truncated or damaged file opens with warnings() and what could be read.
  [[nodiscard]] Status Open(const std::string& path, const ReaderOptions& options = {});
  [[nodiscard]] Status Open(std::shared_ptr<IReadable> input, const ReaderOptions& options = {});

  /// Messages in log_time order (file order among equal times), filtered.
  [[nodiscard]] Status ReadMessages(const ReadMessagesOptions& options, const MessageCallback& callback,
                                    ReadMessagesStats* stats = nullptr);
  /// Checks every CRC in the file: data section, summary, chunks, attachments.
  [[nodiscard]] Status Verify();
  /// Reads an attachment located by attachment_indexes(), checking its CRC.
  [[nodiscard]] Result<Attachment> ReadAttachment(const AttachmentIndex& index);

  [[nodiscard]] const Header& header() const { return header_; }
  [[nodiscard]] const std::map<std::uint16_t, Schema>& schemas() const { return schemas_; }
  [[nodiscard]] const std::map<std::uint16_t, Channel>& channels() const { return channels_; }
  /// From the summary, or rebuilt by the scan (then without message index offsets).
  [[nodiscard]] const std::vector<ChunkIndex>& chunk_indexes() const { return chunk_indexes_; }
  [[nodiscard]] const std::vector<AttachmentIndex>& attachment_indexes() const { return attachment_indexes_; }
  [[nodiscard]] const std::vector<Metadata>& metadata() const { return metadata_; }
  /// The file's Statistics record, or (scan) counts of what the scan found.
  [[nodiscard]] const Statistics& statistics() const { return statistics_; }
  /// True when the summary was used (the fast path).
  [[nodiscard]] bool used_summary() const { return used_summary_; }
  /// True when the file ends with a valid footer and magic.
  [[nodiscard]] bool complete() const { return complete_; }
  /// [bytes] end of the last intact record of the data section (scan), or file size.
  [[nodiscard]] std::uint64_t valid_data_end() const { return valid_data_end_; }
  [[nodiscard]] std::uint64_t file_size() const { return file_size_; }
  /// Problems found while opening: "no footer: ...", "summary CRC mismatch ...".
  [[nodiscard]] const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  // A unit of message reading: a chunk, or one message record outside chunks.
  struct Block {
    Timestamp start_time = 0;
    Timestamp end_time = 0;
    std::uint64_t offset = 0;
    std::uint64_t length = 0;  // whole record
    bool is_chunk = true;
  };

  Status OpenImpl(std::shared_ptr<IReadable> input, const ReaderOptions& options);
  Status ReadSummary(std::uint64_t summary_start, std::uint64_t footer_offset, std::uint32_t summary_crc,
                     std::uint64_t summary_offset_start);
  Status Scan();
  Status ReadRecordAt(std::uint64_t offset, std::uint8_t& opcode, std::vector<std::uint8_t>& content);
  Status LoadChunk(const Block& block, std::vector<std::uint8_t>& records);
  Status ParseChunkHeader(const std::vector<std::uint8_t>& content, std::uint64_t offset, ChunkIndex& out,
                          std::uint64_t& records_pos, std::uint32_t& crc) const;
  void AddSchemaOrChannel(std::uint8_t opcode, const std::uint8_t* data, std::uint64_t size);
  void Clear();

  ReaderOptions options_;
  std::shared_ptr<IReadable> input_;
  std::uint64_t file_size_ = 0;
  Header header_;
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<AttachmentIndex> attachment_indexes_;
  std::vector<MetadataIndex> metadata_indexes_;
  std::vector<Metadata> metadata_;
  Statistics statistics_;
  std::vector<Block> blocks_;
  bool used_summary_ = false;
  bool complete_ = false;
  std::uint64_t valid_data_end_ = 0;
  std::uint64_t data_end_offset_ = 0;  // offset of the Data End record, 0 if not seen
  std::uint32_t data_crc_ = 0;         // from the Data End record
  std::uint64_t summary_start_ = 0;
  std::uint64_t footer_offset_ = 0;
  std::uint32_t summary_crc_ = 0;
  std::vector<std::string> warnings_;
  std::vector<std::byte> io_;
};

}  // namespace rover::mcap
