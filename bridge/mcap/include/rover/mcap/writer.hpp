#pragma once
// Chunked, indexed MCAP writer (https://mcap.dev/spec): Header, chunks of Schema /
// Channel / Message records followed by their Message Index records, Data End with the
// data-section CRC, then the summary (schemas, channels, chunk / attachment / metadata
// indexes, statistics), Summary Offset records, Footer with the summary CRC, and magic.
//
// Crash safety: Flush() closes the open chunk and hands everything to the OS, so a
// SIGKILL loses at most what was written after the last Flush(); the file then has no
// summary or footer, and Recover() (recover.hpp) rebuilds them.
//
// Splitting: Close() the writer and Open() it again on the next file (the recorder
// decides when, e.g. from BytesWritten() or the log time span).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rover/mcap/crc32.hpp"
#include "rover/mcap/io.hpp"
#include "rover/mcap/records.hpp"
#include "rover/mcap/status.hpp"

namespace rover::mcap {

struct WriterOptions {
  /// "" for DDS recordings (schema encoding omgidl, message encoding cdr); "ros2" only
  /// for files that follow the ros2 profile (ros2msg/ros2idl schemas).
  std::string profile;
  std::string library = "roverlink";
  Compression compression = Compression::kZstd;
  /// 0 = a fast default (zstd level 1, lz4 default acceleration); zstd 1..19, lz4 HC 3..12.
  int compression_level = 0;
  /// false: messages go straight into the data section (no chunks, no message indexes).
  bool chunked = true;
  /// [bytes] a chunk is closed once its uncompressed records reach this size.
  std::uint64_t chunk_size_bytes = 1024 * 1024;
  bool message_indexes = true;
  /// Summary section (schemas, channels, chunk indexes, statistics) and summary offsets.
  bool summary = true;
  /// CRC32 of every chunk, the data section and the summary.
  bool crcs = true;
  /// Flush() also fsyncs. A SIGKILL does not need it (the kernel has the bytes); a power
  /// loss does, at the cost of a disk round trip per flush.
  bool sync_on_flush = false;
};

class Compressor;

class Writer {
 public:
  Writer();
  /// Closes an open file, ignoring errors: call Close() to see them.
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  [[nodiscard]] Status Open(const std::string& path, const WriterOptions& options = {});
  [[nodiscard]] Status Open(std::unique_ptr<IWritable> output, const WriterOptions& options = {});

  /// Registers a schema; schema.id == 0 assigns the next free id. Adding an identical
  /// schema again returns its id; a different one under a used id is an error.
  [[nodiscard]] Result<std::uint16_t> AddSchema(const Schema& schema);
  /// Registers a channel (schema_id 0 = schema-less); channel.id == 0 assigns one.
  [[nodiscard]] Result<std::uint16_t> AddChannel(const Channel& channel);
  /// Appends one message; its bytes are copied.
  [[nodiscard]] Status Write(const Message& message);
  [[nodiscard]] Status WriteMetadata(const Metadata& metadata);
  /// Attachments go in the data section between chunks (the open chunk is closed first).
  [[nodiscard]] Status WriteAttachment(const Attachment& attachment);

  /// Closes the open chunk (writing its message indexes) and flushes the output.
  [[nodiscard]] Status Flush();
  /// Writes Data End, the summary, summary offsets, footer and magic; closes the output.
  [[nodiscard]] Status Close();

  [[nodiscard]] bool IsOpen() const { return output_ != nullptr; }
  /// [bytes] in the file so far plus the open chunk's uncompressed records.
  [[nodiscard]] std::uint64_t BytesWritten() const;
  /// What the Statistics record will say if the file were closed now.
  [[nodiscard]] const Statistics& statistics() const { return stats_; }
  /// The output after Close() (e.g. a BufferWritable's bytes); nullptr while open.
  [[nodiscard]] std::unique_ptr<IWritable> ReleaseOutput();

 private:
  Status WriteRaw(const std::uint8_t* data, std::size_t size);
  Status WriteRaw(const std::vector<std::uint8_t>& bytes) { return WriteRaw(bytes.data(), bytes.size()); }
  Status WriteRecordToData(const std::vector<std::uint8_t>& record);
  Status CloseChunk();
  void Reset();

  WriterOptions options_;
  std::unique_ptr<IWritable> output_;
  std::unique_ptr<IWritable> closed_output_;
  std::unique_ptr<Compressor> compressor_;
  std::uint64_t offset_ = 0;  // [bytes] written to output_
  Crc32Accumulator data_crc_;
  Crc32Accumulator summary_crc_;
  bool in_summary_ = false;
  std::vector<Schema> schemas_;  // by id order of registration
  std::vector<Channel> channels_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<AttachmentIndex> attachment_indexes_;
  std::vector<MetadataIndex> metadata_indexes_;
  Statistics stats_;
  // The open chunk: uncompressed records and, per channel id, (log_time, offset) pairs.
  std::vector<std::uint8_t> chunk_;
  std::vector<std::vector<std::pair<Timestamp, std::uint64_t>>> chunk_message_index_;
  std::vector<bool> channel_known_;            // by channel id
  std::vector<std::uint16_t> chunk_channels_;  // channel ids with entries in the open chunk
  Timestamp chunk_start_time_ = 0;
  Timestamp chunk_end_time_ = 0;
  bool chunk_has_messages_ = false;
  std::vector<std::uint8_t> scratch_;
  std::vector<std::uint8_t> compressed_;
};

}  // namespace rover::mcap
