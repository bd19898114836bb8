// The summary: its CRC, its records (schemas, channels, indexes, statistics), and the
// decision whether it is enough to read the file without a scan.
#include "rover/mcap/reader.hpp"

#include <algorithm>

#include "reader_internal.hpp"
#include "rover/mcap/crc32.hpp"
#include "wire.hpp"

namespace rover::mcap {

using wire::Cursor;

std::string Reader::MissingFromSummary(bool have_chunk_indexes, bool have_stats) const {
  if (!have_stats) return "no statistics";
  const Statistics& st = statistics_;
  if (!have_chunk_indexes && st.message_count > 0) return "no chunk indexes";
  if (st.chunk_count > chunk_indexes_.size()) return "fewer chunk indexes than chunks";
  if (st.channel_count > channels_.size()) return "fewer channels than the statistics count";
  if (st.schema_count > schemas_.size()) return "fewer schemas than the statistics count";
  if (st.attachment_count > attachment_indexes_.size()) return "no index for some attachments";
  if (st.metadata_count > metadata_indexes_.size()) return "no index for some metadata";
  for (const auto& [id, n] : st.channel_message_counts) {
    if (n > 0 && channels_.count(id) == 0)
      return "channel " + std::to_string(id) + " only in the data section";
  }
  for (const ChunkIndex& ci : chunk_indexes_) {
    for (const auto& [id, offset] : ci.message_index_offsets) {
      if (channels_.count(id) == 0) return "channel " + std::to_string(id) + " only in the data section";
    }
  }
  for (const auto& [id, channel] : channels_) {
    if (channel.schema_id != 0 && schemas_.count(channel.schema_id) == 0) {
      return "schema " + std::to_string(channel.schema_id) + " only in the data section";
    }
  }
  return {};
}

Status Reader::ReadSummary(std::uint64_t summary_start, std::uint64_t footer_offset,
                           std::uint32_t summary_crc, std::uint64_t summary_offset_start) {
  std::vector<std::byte> scratch;
  const std::uint8_t* bytes = nullptr;
  if (Status s = FetchSummary(summary_start, footer_offset, summary_crc, scratch, bytes); !s.ok()) return s;
  std::uint64_t end = footer_offset;
  if (summary_offset_start != 0 && summary_offset_start >= summary_start &&
      summary_offset_start <= footer_offset) {
    end = summary_offset_start;
  }
  bool have_stats = false;
  bool have_chunk_indexes = false;
  if (Status s = ParseSummaryRecords(bytes, summary_start, end, have_chunk_indexes, have_stats); !s.ok()) {
    return s;
  }
  ReadIndexedMetadata(scratch);
  used_summary_ = true;
  scan_reason_ = MissingFromSummary(have_chunk_indexes, have_stats);
  if (scan_reason_.empty()) {
    valid_data_end_ = file_size_;
    BlocksFromChunkIndexes();
    return Status::Ok();
  }
  // A valid summary that lacks a group: the spec makes every group optional, so this is
  // no damage. The data section is scanned for what is missing; the summary's schemas,
  // channels and index-located attachments and metadata are kept (the scan dedups).
  chunk_indexes_.clear();
  statistics_ = Statistics{};
  const Status s = Scan();
  valid_data_end_ = file_size_;
  return s;
}

Status Reader::FetchSummary(std::uint64_t summary_start, std::uint64_t footer_offset,
                            std::uint32_t summary_crc, std::vector<std::byte>& scratch,
                            const std::uint8_t*& bytes) {
  if (summary_start < valid_data_end_ || summary_start > footer_offset) {
    return Status(StatusCode::kMalformed, "footer's summary_start " + std::to_string(summary_start) +
                                              " lies outside the file's data");
  }
  // The CRC covers the summary through the footer's summary_offset_start field.
  const std::uint64_t crc_end = footer_offset + 1 + 8 + 8 + 8;
  if (crc_end - summary_start > options_.max_record_bytes) {
    return Status(StatusCode::kMalformed,
                  "summary of " + std::to_string(crc_end - summary_start) + " bytes is above the cap");
  }
  if (Status s = Fetch(summary_start, crc_end - summary_start, scratch, bytes); !s.ok()) return s;
  if (summary_crc != 0) {
    const std::uint32_t actual = Crc32(bytes, static_cast<std::size_t>(crc_end - summary_start));
    if (actual != summary_crc) {
      return Status(StatusCode::kCrcMismatch, "summary CRC is " + std::to_string(actual) + ", footer says " +
                                                  std::to_string(summary_crc));
    }
  }
  return Status::Ok();
}

Status Reader::ParseSummaryRecords(const std::uint8_t* bytes, std::uint64_t summary_start, std::uint64_t end,
                                   bool& have_chunk_indexes, bool& have_stats) {
  Cursor c(bytes, end - summary_start);
  while (c.remaining() > 0) {
    std::uint8_t op = 0;
    std::uint64_t len = 0;
    const std::uint64_t record_offset = summary_start + c.pos();
    if (!c.U8(op) || !c.U64(len) || len > c.remaining()) {
      return Status(StatusCode::kMalformed, "summary record" + At(record_offset) + " overruns the summary");
    }
    const Cursor body(c.here(), len);
    bool ok = true;
    switch (static_cast<Opcode>(op)) {
      case Opcode::kSchema:
      case Opcode::kChannel: (void)AddSchemaOrChannel(op, c.here(), len); break;
      case Opcode::kChunkIndex: {
        ChunkIndex ci;
        ok = wire::ParseChunkIndex(body, ci);
        if (ok && (ci.chunk_start_offset < valid_data_end_ || ci.chunk_start_offset > summary_start ||
                   ci.chunk_length > summary_start - ci.chunk_start_offset)) {
          return Status(StatusCode::kMalformed,
                        "chunk index" + At(record_offset) + " points outside the data");
        }
        if (ok) chunk_indexes_.push_back(std::move(ci));
        have_chunk_indexes = true;
        break;
      }
      case Opcode::kAttachmentIndex: {
        AttachmentIndex ai;
        ok = wire::ParseAttachmentIndex(body, ai);
        if (ok) attachment_indexes_.push_back(std::move(ai));
        break;
      }
      case Opcode::kMetadataIndex: {
        MetadataIndex mi;
        ok = wire::ParseMetadataIndex(body, mi);
        if (ok) metadata_indexes_.push_back(std::move(mi));
        break;
      }
      case Opcode::kStatistics:
        ok = wire::ParseStatistics(body, statistics_);
        have_stats = ok;
        break;
      default: break;  // summary offsets and unknown opcodes: skipped, as the spec says
    }
    if (!ok) {
      return Status(StatusCode::kMalformed,
                    "malformed summary record (opcode " + std::to_string(op) + ")" + At(record_offset));
    }
    c.Skip(len);
  }
  return Status::Ok();
}

void Reader::ReadIndexedMetadata(std::vector<std::byte>& scratch) {
  for (const MetadataIndex& mi : metadata_indexes_) {
    RecordView r;
    Metadata m;
    if (!RecordAt(mi.offset, scratch, r).ok() || r.opcode != static_cast<std::uint8_t>(Opcode::kMetadata) ||
        !wire::ParseMetadata(Cursor(r.content, r.length), m)) {
      warnings_.push_back("metadata index '" + mi.name + "' points to no metadata record");
      continue;
    }
    metadata_.push_back(std::move(m));
  }
}

void Reader::BlocksFromChunkIndexes() {
  std::sort(chunk_indexes_.begin(), chunk_indexes_.end(), [](const ChunkIndex& a, const ChunkIndex& b) {
    return a.chunk_start_offset < b.chunk_start_offset;
  });
  for (std::size_t i = 0; i < chunk_indexes_.size(); ++i) {
    const ChunkIndex& ci = chunk_indexes_[i];
    blocks_.push_back({ci.message_start_time, ci.message_end_time, ci.chunk_start_offset, ci.chunk_length,
                       true, static_cast<std::ptrdiff_t>(i)});
  }
}

}  // namespace rover::mcap
