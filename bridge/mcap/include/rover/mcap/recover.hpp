#pragma once
// Rebuilds a complete MCAP (with summary, indexes, CRCs) from an unfinished or damaged
// one: every intact chunk and message is kept, the torn tail after the last intact
// record is dropped, corrupt chunks are skipped and counted.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rover/mcap/io.hpp"
#include "rover/mcap/writer.hpp"

namespace rover::mcap {

struct RecoverOptions {
  /// Writer settings of the output; compression is taken from the input's first chunk
  /// unless keep_input_compression is false.
  WriterOptions writer;
  bool keep_input_compression = true;
  /// [bytes] cap on one record of the input.
  std::uint64_t max_record_bytes = std::uint64_t{1} << 30;
};

struct RecoverReport {
  std::uint64_t messages_recovered = 0;
  std::uint64_t chunks_recovered = 0;  ///< intact chunks of the input
  std::uint64_t chunks_corrupt = 0;    ///< skipped (CRC, decompression or framing errors)
  std::uint64_t schemas = 0;
  std::uint64_t channels = 0;
  std::uint64_t metadata_recovered = 0;
  std::uint64_t attachments_recovered = 0;
  std::uint64_t input_size_bytes = 0;
  std::uint64_t bytes_lost = 0;  ///< [bytes] torn tail after the last intact record
  bool input_was_complete = false;
  Timestamp first_log_time = 0;    ///< [ns]
  Timestamp last_log_time = 0;     ///< [ns] the last message kept
  std::vector<std::string> notes;  ///< what was wrong with the input
};

/// Writes the rebuilt file to output (not closed: the caller owns it).
[[nodiscard]] Result<RecoverReport> Recover(std::shared_ptr<IReadable> input, IWritable& output,
                                            const RecoverOptions& options = {});
[[nodiscard]] Result<RecoverReport> Recover(const std::string& input_path, const std::string& output_path,
                                            const RecoverOptions& options = {});

/// One paragraph for the CLI: "recovered 1234 messages in 5 chunks; lost 789 bytes ...".
[[nodiscard]] std::string FormatRecoverReport(const RecoverReport& report);

}  // namespace rover::mcap
