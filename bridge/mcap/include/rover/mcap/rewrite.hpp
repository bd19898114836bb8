#pragma once
// Rewrites recordings into one new file: a log-time range of one (cut), some of its
// channels (filter), several merged in log-time order (merge), or all three at once.
//
// The output is a complete file (summary, chunk and message indexes, CRCs) written
// atomically (AtomicFileWritable: never half a file under its name). Schemas and
// channels are kept, deduplicated across inputs: a topic recorded with the same
// schema, encoding and metadata in several files (a split recording) is one channel.
// Metadata records are copied (identical ones once). Messages keep their sequence,
// publish time and bytes. A latched channel (which ones, the caller says: roverlink
// knows them by their recorded durability) gets its newest message from before the
// cut written again at the cut's start, with log time = start_time, so whoever opens
// or plays the cut has it, as a late-joining DDS reader would. A latched sample met
// again (the copy a split file or a cut starts with: same publish time and bytes,
// later log time) is written once, so the merge of a split recording is the recording.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "rover/mcap/records.hpp"
#include "rover/mcap/status.hpp"
#include "rover/mcap/writer.hpp"

namespace rover::mcap {

struct RewriteOptions {
  Timestamp start_time = 0;            ///< [ns] inclusive, log time
  Timestamp end_time = ~Timestamp{0};  ///< [ns] inclusive, log time
  /// The two times above count from the inputs' first message (what `info` calls the
  /// start) instead of being log times.
  bool times_from_first_message = false;
  /// The channels to keep; empty = every channel.
  std::function<bool(const Channel&)> keep;
  /// The channels whose newest message before start_time is repeated at start_time;
  /// empty = none.
  std::function<bool(const Channel&)> latched;
  /// Output settings; the profile is the inputs' (they must all have the same).
  WriterOptions writer;
  /// Skip input chunks that fail to read (CRC, decompression) instead of stopping;
  /// each is counted and named in the report.
  bool skip_corrupt_chunks = false;
  /// [ns] several inputs are merged this much log time at a time, so memory holds one
  /// window of their messages, never whole files.
  Timestamp merge_window_ns = 1'000'000'000;
};

struct RewriteReport {
  std::uint64_t inputs = 0;
  std::uint64_t messages_written = 0;  ///< including the repeated latched ones
  std::uint64_t latched_repeated = 0;
  /// Latched samples met again (same publish time and bytes: a split file's or an
  /// earlier cut's copy) and not written twice.
  std::uint64_t latched_repeats_dropped = 0;
  std::uint64_t schemas = 0;   ///< in the output
  std::uint64_t channels = 0;  ///< in the output
  std::uint64_t metadata = 0;  ///< metadata records copied
  std::uint64_t chunks_skipped = 0;
  Timestamp first_log_time = 0;    ///< [ns] of the output's first message (0: none)
  Timestamp last_log_time = 0;     ///< [ns]
  std::vector<std::string> notes;  ///< the inputs' warnings and skipped chunks, by file
};

/// Errors: kInvalidArgument (no input, the output is one of the inputs, an empty
/// range, inputs of different profiles), the input's own error for a file that does
/// not open, kIoError for the output. On any error nothing is left at output_path.
[[nodiscard]] Result<RewriteReport> Rewrite(const std::vector<std::string>& input_paths,
                                            const std::string& output_path, const RewriteOptions& options);

/// One paragraph for the CLI: "wrote 1234 messages on 5 channels ...".
[[nodiscard]] std::string FormatRewriteReport(const RewriteReport& report, const std::string& output_path);

}  // namespace rover::mcap
