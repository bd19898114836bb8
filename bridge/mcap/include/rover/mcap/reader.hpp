#pragma once
// MCAP reader for untrusted files, lenient where the specification asks readers to be
// (records longer than the fields known, any subset of the summary groups, repeated
// schemas and channels, schema-less channels, attachments and metadata with or without
// indexes, chunks with or without message indexes, unknown opcodes, log times out of
// order). Open() takes what the summary holds and scans the data section for whatever
// it lacks; it scans the whole file when there is no valid footer or summary (an
// unfinished recording, a damaged summary). Nothing here throws on bad input or
// allocates more than the file could hold (and ReaderOptions caps that): problems are
// Status values and warnings(). Design notes: docs/MCAP.md.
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

class Decompressor;

struct ReaderOptions {
  /// Ignore the summary and scan the data section (what Recover() does).
  bool force_scan = false;
  /// [bytes] cap on one record or decompressed chunk; larger ones are malformed.
  std::uint64_t max_record_bytes = std::uint64_t{1} << 30;
  /// Check each chunk's uncompressed CRC when it is read.
  bool verify_chunk_crcs = true;
};

enum class ReadOrder {
  kLogTime,  ///< by log_time, ties in file order (what playback needs)
  kFile,     ///< as stored: chunk by chunk, records in chunk order (cheapest)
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
  ReadOrder order = ReadOrder::kLogTime;
};

/// A message handed to the callback; data is valid only during the call.
struct MessageView {
  const Message& message;
  const Channel& channel;
  const Schema* schema;  ///< nullptr for a schema-less channel
};

struct ReadMessagesStats {
  std::uint64_t messages = 0;  ///< delivered to the callback
  std::uint64_t chunks_read = 0;
  std::uint64_t chunks_skipped = 0;            ///< corrupt ones, with skip_corrupt_chunks
  std::uint64_t unknown_channel_messages = 0;  ///< skipped: no Channel record precedes them
  std::vector<std::string> errors;             ///< why each skipped chunk was skipped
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
  /// True when the summary was used (valid footer, summary and CRC).
  [[nodiscard]] bool used_summary() const { return used_summary_; }
  /// True when the data section was scanned: no usable summary, or one that lacks a
  /// group the reader needs (then what it lacks came from the scan; not an error).
  [[nodiscard]] bool scanned() const { return scanned_; }
  /// Why a valid summary was completed by a scan ("" when it was not).
  [[nodiscard]] const std::string& scan_reason() const { return scan_reason_; }
  /// True when the file ends with a valid footer and magic.
  [[nodiscard]] bool complete() const { return complete_; }
  /// [bytes] end of the last intact record of the data section (scan), or file size.
  [[nodiscard]] std::uint64_t valid_data_end() const { return valid_data_end_; }
  [[nodiscard]] std::uint64_t file_size() const { return file_size_; }
  /// Problems found while opening: "no footer: ...", "summary CRC mismatch ...".
  [[nodiscard]] const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  // A unit of message reading: a chunk, or a run of records outside chunks that holds
  // messages (an unchunked file), read in place like a chunk's records.
  struct Block {
    Timestamp start_time = 0;
    Timestamp end_time = 0;
    std::uint64_t offset = 0;
    std::uint64_t length = 0;  // whole record(s)
    bool is_chunk = true;
    // The chunk's index in chunk_indexes_ when it came from the summary (its message
    // index offsets name the channels it holds), else -1.
    std::ptrdiff_t chunk_index = -1;
  };
  // Bytes of one loaded block; reused across blocks so reading allocates per buffer
  // growth, never per message.
  struct BlockBuffer {
    std::vector<std::byte> raw;         // the record as read (when the input is not in memory)
    std::vector<std::uint8_t> records;  // decompressed records (capacity only grows)
  };
  // A record's content, in the input's memory or in a scratch buffer.
  struct RecordView {
    std::uint8_t opcode = 0;
    const std::uint8_t* content = nullptr;
    std::uint64_t length = 0;
  };

  // The data-section scan and ReadMessages' merge, each with its own state
  // (src/reader_scan.cpp, src/reader_messages.cpp).
  class Scanner;
  class MessageMerge;

  Status OpenImpl(std::shared_ptr<IReadable> input, const ReaderOptions& options);
  Status ReadSummary(std::uint64_t summary_start, std::uint64_t footer_offset, std::uint32_t summary_crc,
                     std::uint64_t summary_offset_start);
  /// The summary's bytes (summary_start through the footer's summary_offset_start), CRC checked.
  Status FetchSummary(std::uint64_t summary_start, std::uint64_t footer_offset, std::uint32_t summary_crc,
                      std::vector<std::byte>& scratch, const std::uint8_t*& bytes);
  Status ParseSummaryRecords(const std::uint8_t* bytes, std::uint64_t summary_start, std::uint64_t end,
                             bool& have_chunk_indexes, bool& have_stats);
  void ReadIndexedMetadata(std::vector<std::byte>& scratch);
  /// One block per chunk index, in file order.
  void BlocksFromChunkIndexes();
  std::string MissingFromSummary(bool have_chunk_indexes, bool have_stats) const;
  Status Scan();
  Status Fetch(std::uint64_t offset, std::uint64_t size, std::vector<std::byte>& scratch,
               const std::uint8_t*& out);
  Status RecordAt(std::uint64_t offset, std::vector<std::byte>& scratch, RecordView& out);
  Status ReadRecordAt(std::uint64_t offset, std::uint8_t& opcode, std::vector<std::uint8_t>& content);
  /// The block's records: in place (uncompressed, in memory) or decompressed into buffer.
  Status LoadBlock(const Block& block, BlockBuffer& buffer, const std::uint8_t*& records,
                   std::uint64_t& size);
  Status ParseChunkHeader(const std::uint8_t* content, std::uint64_t length, std::uint64_t offset,
                          ChunkIndex& out, std::uint64_t& records_pos, std::uint32_t& crc) const;
  /// Adds a schema or channel record unless its id is known (the first one wins).
  /// Returns the id of a newly added channel, 0 otherwise.
  std::uint16_t AddSchemaOrChannel(std::uint8_t opcode, const std::uint8_t* data, std::uint64_t size);
  void Clear();

  ReaderOptions options_;
  std::shared_ptr<IReadable> input_;
  const std::uint8_t* data_ = nullptr;  // the input's bytes when in memory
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
  bool scanned_ = false;
  std::string scan_reason_;
  bool complete_ = false;
  std::uint64_t valid_data_end_ = 0;
  std::uint64_t data_end_offset_ = 0;  // offset of the Data End record, 0 if not seen
  std::uint32_t data_crc_ = 0;         // from the Data End record
  std::uint64_t summary_start_ = 0;
  std::uint64_t footer_offset_ = 0;
  std::uint32_t summary_crc_ = 0;
  std::vector<std::string> warnings_;
  std::vector<std::byte> io_;
  std::vector<std::byte> prefix_io_;            // record prefixes, apart from their content (no refill)
  std::shared_ptr<Decompressor> decompressor_;  // shared: Reader stays movable with it incomplete here
};

}  // namespace rover::mcap
