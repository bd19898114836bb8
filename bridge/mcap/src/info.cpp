#include "rover/mcap/info.hpp"

#include <algorithm>
#include <cinttypes>
#include <cstdarg>
#include <cstdio>

namespace rover::mcap {

FileInfo Describe(const Reader& reader) {
  FileInfo info;
  const Statistics& stats = reader.statistics();
  info.file_size_bytes = reader.file_size();
  info.profile = reader.header().profile;
  info.library = reader.header().library;
  info.complete = reader.complete();
  info.used_summary = reader.used_summary();
  info.scan_reason = reader.scan_reason();
  info.message_count = stats.message_count;
  info.start_time = stats.message_start_time;
  info.end_time = stats.message_end_time;
  info.duration_s =
      info.end_time > info.start_time ? static_cast<double>(info.end_time - info.start_time) * 1e-9 : 0.0;
  info.schema_count = static_cast<std::uint32_t>(reader.schemas().size());
  info.attachment_count = static_cast<std::uint32_t>(reader.attachment_indexes().size());
  info.metadata_count = static_cast<std::uint32_t>(reader.metadata().size());
  info.metadata = reader.metadata();
  for (const auto& [id, channel] : reader.channels()) {
    ChannelInfo c;
    c.id = id;
    c.topic = channel.topic;
    c.message_encoding = channel.message_encoding;
    c.metadata = channel.metadata;
    const auto schema = reader.schemas().find(channel.schema_id);
    if (schema != reader.schemas().end()) {
      c.schema_name = schema->second.name;
      c.schema_encoding = schema->second.encoding;
    }
    const auto count = stats.channel_message_counts.find(id);
    c.message_count = count != stats.channel_message_counts.end() ? count->second : 0;
    c.rate_hz = info.duration_s > 0.0 ? static_cast<double>(c.message_count) / info.duration_s : 0.0;
    info.channels.push_back(std::move(c));
  }
  info.chunks = reader.chunk_indexes();
  for (const ChunkIndex& ci : info.chunks) {
    CompressionInfo& c = info.compression[ci.compression];
    ++c.chunks;
    c.compressed_bytes += ci.compressed_size;
    c.uncompressed_bytes += ci.uncompressed_size;
  }
  info.warnings = reader.warnings();
  return info;
}

namespace {

// printf-style append; the attribute lets -Wformat check every call site.
__attribute__((format(printf, 2, 3))) void Append(std::string& out, const char* format, ...) {
  char line[512];
  std::va_list args;
  va_start(args, format);
  const int n = std::vsnprintf(line, sizeof(line), format, args);
  va_end(args);
  if (n > 0) out.append(line, std::min(static_cast<std::size_t>(n), sizeof(line) - 1));
}

}  // namespace

std::string FormatInfo(const FileInfo& info) {
  std::string out;
  Append(out, "size:        %" PRIu64 " bytes%s\n", info.file_size_bytes,
         info.complete ? "" : "  (UNFINISHED: no footer; run `recover`)");
  const std::string index = !info.used_summary         ? "scanned"
                            : info.scan_reason.empty() ? "summary"
                                                       : "summary + scan (" + info.scan_reason + ")";
  Append(out, "library:     %s  profile: '%s'  index: %s\n", info.library.c_str(), info.profile.c_str(),
         index.c_str());
  Append(out, "messages:    %" PRIu64 "\n", info.message_count);
  Append(out, "duration:    %.3f s  (start %" PRIu64 " ns, end %" PRIu64 " ns)\n", info.duration_s,
         info.start_time, info.end_time);
  for (const auto& [name, c] : info.compression) {
    const double ratio = c.compressed_bytes > 0 ? static_cast<double>(c.uncompressed_bytes) /
                                                      static_cast<double>(c.compressed_bytes)
                                                : 0.0;
    Append(out, "compression: %-5s %" PRIu64 " chunks, %" PRIu64 " -> %" PRIu64 " bytes (%.2fx)\n",
           name.empty() ? "none" : name.c_str(), c.chunks, c.uncompressed_bytes, c.compressed_bytes, ratio);
  }
  Append(out, "channels:    %zu  schemas: %u  attachments: %u  metadata: %u\n", info.channels.size(),
         info.schema_count, info.attachment_count, info.metadata_count);
  for (const ChannelInfo& c : info.channels) {
    Append(out, "  (%u) %-32s %-36s %10" PRIu64 " msgs %9.2f Hz  %s\n", static_cast<unsigned>(c.id),
           c.topic.c_str(), c.schema_name.empty() ? "(no schema)" : c.schema_name.c_str(), c.message_count,
           c.rate_hz, c.message_encoding.c_str());
  }
  for (const Metadata& m : info.metadata) {
    Append(out, "metadata:    %s\n", m.name.c_str());
    for (const auto& [key, value] : m.metadata) {
      out.append("  ").append(key).append(": ").append(value).append("\n");
    }
  }
  for (const std::string& w : info.warnings) out += "warning: " + w + "\n";
  return out;
}

}  // namespace rover::mcap
