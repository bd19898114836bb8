#include "rover/mcap/reader.hpp"

#include <algorithm>
#include <cstring>

#include "compression.hpp"
#include "rover/mcap/crc32.hpp"
#include "wire.hpp"

namespace rover::mcap {

using wire::Cursor;

namespace {

std::string At(std::uint64_t offset) { return " at offset " + std::to_string(offset); }

const std::uint8_t* U8(const std::vector<std::byte>& v) {
  return reinterpret_cast<const std::uint8_t*>(v.data());
}

constexpr auto kSchemaOp = static_cast<std::uint8_t>(Opcode::kSchema);
constexpr auto kChannelOp = static_cast<std::uint8_t>(Opcode::kChannel);
constexpr auto kMessageOp = static_cast<std::uint8_t>(Opcode::kMessage);
constexpr auto kChunkOp = static_cast<std::uint8_t>(Opcode::kChunk);

// [bytes] a run of records outside chunks is cut into blocks of about this size, so a
// reader of a file that is not in memory holds a bounded piece of it.
constexpr std::uint64_t kLooseBlockBytes = 4u << 20;

}  // namespace

void Reader::Clear() { *this = Reader(); }

Status Reader::Open(const std::string& path, const ReaderOptions& options) {
  auto file = FileReadable::Open(path);
  if (!file.ok()) return file.status();
  return Open(std::shared_ptr<IReadable>(std::move(file).value()), options);
}

Status Reader::Fetch(std::uint64_t offset, std::uint64_t size, std::vector<std::byte>& scratch,
                     const std::uint8_t*& out) {
  if (offset > file_size_ || size > file_size_ - offset) {
    return Status(StatusCode::kTruncated, "read of " + std::to_string(size) + " bytes" + At(offset) +
                                              " runs past the end of the file (" +
                                              std::to_string(file_size_) + " bytes)");
  }
  if (data_ != nullptr) {
    out = data_ + offset;
    return Status::Ok();
  }
  if (Status s = input_->Read(offset, size, scratch); !s.ok()) return s;
  out = U8(scratch);
  return Status::Ok();
}

Status Reader::RecordAt(std::uint64_t offset, std::vector<std::byte>& scratch, RecordView& out) {
  if (offset > file_size_ || file_size_ - offset < wire::kRecordPrefixBytes) {
    return Status(StatusCode::kTruncated, "record header" + At(offset) + " runs past the end of the file (" +
                                              std::to_string(file_size_) + " bytes)");
  }
  const std::uint8_t* p = nullptr;
  if (Status s = Fetch(offset, wire::kRecordPrefixBytes, prefix_io_, p); !s.ok()) return s;
  out.opcode = p[0];
  out.length = wire::LoadU64(p + 1);
  const std::uint64_t remaining = file_size_ - offset - wire::kRecordPrefixBytes;
  if (out.length > remaining) {
    return Status(StatusCode::kTruncated, "record (opcode " + std::to_string(out.opcode) + ")" + At(offset) +
                                              " declares " + std::to_string(out.length) + " bytes but only " +
                                              std::to_string(remaining) + " remain");
  }
  if (out.length > options_.max_record_bytes) {
    return Status(StatusCode::kMalformed, "record" + At(offset) + " declares " + std::to_string(out.length) +
                                              " bytes, above the " +
                                              std::to_string(options_.max_record_bytes) + "-byte cap");
  }
  return Fetch(offset + wire::kRecordPrefixBytes, out.length, scratch, out.content);
}

Status Reader::ReadRecordAt(std::uint64_t offset, std::uint8_t& opcode, std::vector<std::uint8_t>& content) {
  RecordView r;
  if (Status s = RecordAt(offset, io_, r); !s.ok()) return s;
  opcode = r.opcode;
  content.assign(r.content, r.content + r.length);
  return Status::Ok();
}

std::uint16_t Reader::AddSchemaOrChannel(std::uint8_t opcode, const std::uint8_t* data, std::uint64_t size) {
  // Repeats (in the summary and in every chunk that uses them) are the norm: the id is
  // checked before anything is parsed or allocated.
  if (size >= 2) {
    const std::uint16_t id = wire::LoadU16(data);
    if (opcode == kSchemaOp ? schemas_.count(id) > 0 : channels_.count(id) > 0) return 0;
  }
  if (opcode == kSchemaOp) {
    Schema s;
    if (!wire::ParseSchema(Cursor(data, size), s)) {
      warnings_.push_back("malformed schema record skipped");
    } else if (s.id != 0) {  // id 0 is reserved (no schema): such a record is ignored
      schemas_.emplace(s.id, std::move(s));
    }
    return 0;
  }
  Channel c;
  if (!wire::ParseChannel(Cursor(data, size), c)) {
    warnings_.push_back("malformed channel record skipped");
    return 0;
  }
  const std::uint16_t id = c.id;
  channels_.emplace(id, std::move(c));
  return id;
}

Status Reader::Open(std::shared_ptr<IReadable> input, const ReaderOptions& options) {
  Status s = OpenImpl(std::move(input), options);
  if (!s.ok()) Clear();  // a failed Open leaves nothing half-read behind
  return s;
}

Status Reader::OpenImpl(std::shared_ptr<IReadable> input, const ReaderOptions& options) {
  Clear();
  if (input == nullptr) return Status(StatusCode::kInvalidArgument, "null input");
  options_ = options;
  input_ = std::move(input);
  file_size_ = input_->Size();
  data_ = reinterpret_cast<const std::uint8_t*>(input_->Data());
  decompressor_ = std::make_shared<Decompressor>();
  if (file_size_ < kMagic.size()) {
    return Status(StatusCode::kBadMagic,
                  "not an MCAP file: it is " + std::to_string(file_size_) + " bytes, shorter than the magic");
  }
  const std::uint8_t* magic = nullptr;
  if (Status s = Fetch(0, kMagic.size(), io_, magic); !s.ok()) return s;
  if (!std::equal(kMagic.begin(), kMagic.end(), magic)) {
    return Status(StatusCode::kBadMagic, "not an MCAP file: it does not start with the MCAP v0 magic");
  }
  valid_data_end_ = kMagic.size();
  RecordView header;
  if (Status s = RecordAt(kMagic.size(), io_, header); !s.ok()) {
    warnings_.push_back("no complete header record: " + s.ToString());
    return Status::Ok();
  }
  if (header.opcode != static_cast<std::uint8_t>(Opcode::kHeader)) {
    return Status(StatusCode::kMalformed,
                  "the first record is opcode " + std::to_string(header.opcode) + ", not a Header");
  }
  if (!wire::ParseHeader(Cursor(header.content, header.length), header_)) {
    warnings_.push_back("malformed header record");
  }
  const std::uint64_t header_end = kMagic.size() + wire::kRecordPrefixBytes + header.length;
  valid_data_end_ = header_end;

  // Footer + magic at the very end.
  if (file_size_ >= header_end + wire::kFooterRecordBytes + kMagic.size()) {
    const std::uint64_t footer_offset = file_size_ - kMagic.size() - wire::kFooterRecordBytes;
    const std::uint8_t* p = nullptr;
    if (Fetch(footer_offset, wire::kFooterRecordBytes + kMagic.size(), io_, p).ok() &&
        p[0] == static_cast<std::uint8_t>(Opcode::kFooter) && wire::LoadU64(p + 1) == 20 &&
        std::equal(kMagic.begin(), kMagic.end(), p + wire::kFooterRecordBytes)) {
      complete_ = true;
      footer_offset_ = footer_offset;
      summary_start_ = wire::LoadU64(p + 9);
      const std::uint64_t summary_offset_start = wire::LoadU64(p + 17);
      summary_crc_ = wire::LoadU32(p + 25);
      if (!options_.force_scan && summary_start_ != 0) {
        const Status st = ReadSummary(summary_start_, footer_offset, summary_crc_, summary_offset_start);
        if (st.ok()) return Status::Ok();
        warnings_.push_back("summary unusable, scanning the file instead: " + st.ToString());
      }
    }
  }
  if (!complete_) warnings_.push_back("no footer: the file is unfinished or truncated; scanning it");
  // The scan starts from a clean index (a half-read summary may have left entries).
  used_summary_ = false;
  schemas_.clear();
  channels_.clear();
  chunk_indexes_.clear();
  attachment_indexes_.clear();
  metadata_indexes_.clear();
  metadata_.clear();
  blocks_.clear();
  statistics_ = Statistics{};
  return Scan();
}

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
  std::vector<std::byte> scratch;
  const std::uint8_t* bytes = nullptr;
  if (Status s = Fetch(summary_start, crc_end - summary_start, scratch, bytes); !s.ok()) return s;
  if (summary_crc != 0) {
    const std::uint32_t actual = Crc32(bytes, static_cast<std::size_t>(crc_end - summary_start));
    if (actual != summary_crc) {
      return Status(StatusCode::kCrcMismatch, "summary CRC is " + std::to_string(actual) + ", footer says " +
                                                  std::to_string(summary_crc));
    }
  }
  std::uint64_t end = footer_offset;
  if (summary_offset_start != 0 && summary_offset_start >= summary_start &&
      summary_offset_start <= footer_offset) {
    end = summary_offset_start;
  }
  Cursor c(bytes, end - summary_start);
  bool have_stats = false;
  bool have_chunk_indexes = false;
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
  used_summary_ = true;
  scan_reason_ = MissingFromSummary(have_chunk_indexes, have_stats);
  if (scan_reason_.empty()) {
    valid_data_end_ = file_size_;
    std::sort(chunk_indexes_.begin(), chunk_indexes_.end(), [](const ChunkIndex& a, const ChunkIndex& b) {
      return a.chunk_start_offset < b.chunk_start_offset;
    });
    for (std::size_t i = 0; i < chunk_indexes_.size(); ++i) {
      const ChunkIndex& ci = chunk_indexes_[i];
      blocks_.push_back({ci.message_start_time, ci.message_end_time, ci.chunk_start_offset, ci.chunk_length,
                         true, static_cast<std::ptrdiff_t>(i)});
    }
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

Status Reader::ParseChunkHeader(const std::uint8_t* content, std::uint64_t length, std::uint64_t offset,
                                ChunkIndex& ci, std::uint64_t& records_pos, std::uint32_t& crc) const {
  Cursor c(content, length);
  std::uint64_t records_len = 0;
  if (!c.U64(ci.message_start_time) || !c.U64(ci.message_end_time) || !c.U64(ci.uncompressed_size) ||
      !c.U32(crc) || !c.String(ci.compression) || !c.U64(records_len) || records_len > c.remaining()) {
    return Status(StatusCode::kMalformed, "chunk" + At(offset) + " has a malformed header");
  }
  if (ci.uncompressed_size > options_.max_record_bytes) {
    return Status(StatusCode::kMalformed, "chunk" + At(offset) + " declares " +
                                              std::to_string(ci.uncompressed_size) +
                                              " uncompressed bytes, above the cap");
  }
  records_pos = c.pos();
  ci.compressed_size = records_len;
  ci.chunk_start_offset = offset;
  ci.chunk_length = wire::kRecordPrefixBytes + length;
  return Status::Ok();
}

Status Reader::LoadBlock(const Block& block, BlockBuffer& buffer, const std::uint8_t*& records,
                         std::uint64_t& size) {
  if (!block.is_chunk) {
    // Loose records are stored as they are: read (or point at) the whole run.
    if (block.length > options_.max_record_bytes) {
      return Status(StatusCode::kMalformed, "record run" + At(block.offset) + " above the cap");
    }
    size = block.length;
    return Fetch(block.offset, block.length, buffer.raw, records);
  }
  RecordView r;
  if (Status s = RecordAt(block.offset, buffer.raw, r); !s.ok()) return s;
  if (r.opcode != kChunkOp) {
    return Status(StatusCode::kMalformed,
                  "expected a chunk" + At(block.offset) + ", found opcode " + std::to_string(r.opcode));
  }
  ChunkIndex ci;
  std::uint64_t pos = 0;
  std::uint32_t crc = 0;
  if (Status s = ParseChunkHeader(r.content, r.length, block.offset, ci, pos, crc); !s.ok()) return s;
  if (ci.compression.empty()) {
    if (ci.compressed_size != ci.uncompressed_size) {
      return Status(StatusCode::kMalformed, "chunk" + At(block.offset) + ": uncompressed chunk has " +
                                                std::to_string(ci.compressed_size) +
                                                " bytes of records but declares " +
                                                std::to_string(ci.uncompressed_size));
    }
    records = r.content + pos;  // in place: no copy
  } else {
    const auto n = static_cast<std::size_t>(ci.uncompressed_size);
    if (buffer.records.size() < n) buffer.records.resize(n);
    if (Status s = decompressor_->Decompress(ci.compression, r.content + pos,
                                             static_cast<std::size_t>(ci.compressed_size),
                                             ci.uncompressed_size, buffer.records.data());
        !s.ok()) {
      return Status(s.code(), "chunk" + At(block.offset) + ": " + s.message());
    }
    records = buffer.records.data();
  }
  size = ci.uncompressed_size;
  if (options_.verify_chunk_crcs && crc != 0) {
    const std::uint32_t actual = Crc32(records, static_cast<std::size_t>(size));
    if (actual != crc) {
      return Status(StatusCode::kCrcMismatch, "chunk" + At(block.offset) + ": records CRC is " +
                                                  std::to_string(actual) + ", chunk says " +
                                                  std::to_string(crc));
    }
  }
  return Status::Ok();
}

Status Reader::Scan() {
  scanned_ = true;
  std::uint64_t pos = valid_data_end_;  // after the header
  bool in_summary = false;
  std::map<std::uint16_t, std::uint64_t> counts;
  auto note_time = [&](Timestamp t) {
    if (statistics_.message_count == 0 || t < statistics_.message_start_time)
      statistics_.message_start_time = t;
    if (statistics_.message_count == 0 || t > statistics_.message_end_time) statistics_.message_end_time = t;
    ++statistics_.message_count;
  };
  // Attachments and metadata the summary indexed are already known: the scan adds the rest.
  std::set<std::uint64_t> known_attachments;
  for (const AttachmentIndex& ai : attachment_indexes_) known_attachments.insert(ai.offset);
  std::set<std::uint64_t> known_metadata;
  for (const MetadataIndex& mi : metadata_indexes_) known_metadata.insert(mi.offset);
  // The open run of loose records (outside chunks) that holds messages.
  Block loose{0, 0, 0, 0, false, -1};
  bool loose_open = false;
  auto close_loose = [&] {
    if (loose_open) blocks_.push_back(loose);
    loose_open = false;
  };
  BlockBuffer buffer;
  std::vector<std::byte> scratch;
  while (true) {
    if (pos == file_size_) {
      if (!complete_)
        warnings_.push_back("the file ends after " + std::to_string(pos) + " bytes without a footer");
      break;
    }
    RecordView rec;
    if (Status s = RecordAt(pos, scratch, rec); !s.ok()) {
      warnings_.push_back("torn tail: " + s.ToString() + "; " + std::to_string(file_size_ - pos) +
                          " bytes after the last intact record are ignored");
      break;
    }
    const std::uint8_t op = rec.opcode;
    const std::uint64_t record_length = wire::kRecordPrefixBytes + rec.length;
    const Cursor body(rec.content, rec.length);
    if (in_summary) {
      if (op == static_cast<std::uint8_t>(Opcode::kFooter)) {
        if (pos + record_length + kMagic.size() == file_size_) valid_data_end_ = file_size_;
        break;
      }
      pos += record_length;
      continue;
    }
    if (op != kMessageOp && op != kSchemaOp && op != kChannelOp) close_loose();
    switch (static_cast<Opcode>(op)) {
      case Opcode::kSchema:
      case Opcode::kChannel:
        (void)AddSchemaOrChannel(op, rec.content, rec.length);
        if (loose_open) loose.length = pos + record_length - loose.offset;
        break;
      case Opcode::kMessage: {
        if (rec.length < wire::kMessagePrefixBytes) {
          warnings_.push_back("malformed message record" + At(pos) + " skipped");
          break;
        }
        const Timestamp log_time = wire::LoadU64(rec.content + 6);
        if (loose_open && pos + record_length - loose.offset > kLooseBlockBytes) close_loose();
        if (!loose_open) {
          loose = Block{log_time, log_time, pos, 0, false, -1};
          loose_open = true;
        }
        loose.start_time = std::min(loose.start_time, log_time);
        loose.end_time = std::max(loose.end_time, log_time);
        loose.length = pos + record_length - loose.offset;
        note_time(log_time);
        ++counts[wire::LoadU16(rec.content)];
        break;
      }
      case Opcode::kChunk: {
        ChunkIndex ci;
        std::uint64_t records_pos = 0;
        std::uint32_t crc = 0;
        if (Status s = ParseChunkHeader(rec.content, rec.length, pos, ci, records_pos, crc); !s.ok()) {
          warnings_.push_back(s.ToString());
          break;
        }
        chunk_indexes_.push_back(ci);
        const Block block{ci.message_start_time, ci.message_end_time, pos, record_length, true, -1};
        ++statistics_.chunk_count;
        const std::uint8_t* records = nullptr;
        std::uint64_t size = 0;
        if (Status s = LoadBlock(block, buffer, records, size); !s.ok()) {
          warnings_.push_back(s.ToString());
          blocks_.push_back(block);  // reading it reports (or, if asked, skips) the error
          break;
        }
        // The chunk's own time range, from its messages: a writer may leave it 0.
        bool any = false;
        Block actual = block;
        Cursor r(records, size);
        while (r.remaining() > 0) {
          std::uint8_t rop = 0;
          std::uint64_t rlen = 0;
          if (!r.U8(rop) || !r.U64(rlen) || rlen > r.remaining()) {
            warnings_.push_back("chunk" + At(pos) + ": inner record overruns the chunk");
            break;
          }
          if (rop == kSchemaOp || rop == kChannelOp) {
            (void)AddSchemaOrChannel(rop, r.here(), rlen);
          } else if (rop == kMessageOp && rlen >= wire::kMessagePrefixBytes) {
            const Timestamp t = wire::LoadU64(r.here() + 6);
            actual.start_time = any ? std::min(actual.start_time, t) : t;
            actual.end_time = any ? std::max(actual.end_time, t) : t;
            any = true;
            note_time(t);
            ++counts[wire::LoadU16(r.here())];
          }
          r.Skip(rlen);
        }
        blocks_.push_back(actual);
        break;
      }
      case Opcode::kAttachment: {
        if (known_attachments.count(pos) > 0) break;
        Cursor c = body;
        AttachmentIndex ai;
        ai.offset = pos;
        ai.length = record_length;
        if (!c.U64(ai.log_time) || !c.U64(ai.create_time) || !c.String(ai.name) || !c.String(ai.media_type) ||
            !c.U64(ai.data_size)) {
          warnings_.push_back("malformed attachment" + At(pos) + " skipped");
          break;
        }
        attachment_indexes_.push_back(std::move(ai));
        break;
      }
      case Opcode::kMetadata: {
        if (known_metadata.count(pos) > 0) break;
        Metadata m;
        if (!wire::ParseMetadata(body, m)) {
          warnings_.push_back("malformed metadata" + At(pos) + " skipped");
          break;
        }
        metadata_indexes_.push_back({pos, record_length, m.name});
        metadata_.push_back(std::move(m));
        break;
      }
      case Opcode::kDataEnd: {
        Cursor c = body;
        data_end_offset_ = pos;
        if (!c.U32(data_crc_)) data_crc_ = 0;
        in_summary = true;
        break;
      }
      case Opcode::kFooter:
        // A footer without Data End: the data section simply ends here.
        if (pos + record_length + kMagic.size() == file_size_) valid_data_end_ = file_size_;
        break;
      default: break;  // message indexes (rebuilt from chunks), unknown opcodes: skipped per spec
    }
    if (op == static_cast<std::uint8_t>(Opcode::kFooter)) break;
    pos += record_length;
    if (!used_summary_ && (!in_summary || op == static_cast<std::uint8_t>(Opcode::kDataEnd)))
      valid_data_end_ = pos;
  }
  close_loose();
  std::sort(attachment_indexes_.begin(), attachment_indexes_.end(),
            [](const AttachmentIndex& a, const AttachmentIndex& b) { return a.offset < b.offset; });
  statistics_.schema_count = static_cast<std::uint16_t>(std::min<std::size_t>(schemas_.size(), 0xFFFF));
  statistics_.channel_count = static_cast<std::uint32_t>(channels_.size());
  statistics_.attachment_count = static_cast<std::uint32_t>(attachment_indexes_.size());
  statistics_.metadata_count = static_cast<std::uint32_t>(metadata_.size());
  statistics_.channel_message_counts = std::move(counts);
  return Status::Ok();
}

Status Reader::ReadMessages(const ReadMessagesOptions& options, const MessageCallback& callback,
                            ReadMessagesStats* stats) {
  if (input_ == nullptr)
    return Status(StatusCode::kInvalidArgument, "ReadMessages before a successful Open()");
  ReadMessagesStats local;
  ReadMessagesStats& st = stats != nullptr ? *stats : local;
  st = ReadMessagesStats{};

  // With a topic filter, a chunk whose message indexes name only known, unwanted
  // channels is not read at all (an indexed read); one naming none, or a channel not
  // yet known (defined inside a chunk), is.
  auto holds_wanted = [&](const Block& b) {
    if (options.topics.empty() || b.chunk_index < 0) return true;
    const auto& offsets = chunk_indexes_[static_cast<std::size_t>(b.chunk_index)].message_index_offsets;
    if (offsets.empty()) return true;
    for (const auto& [id, offset] : offsets) {
      const auto it = channels_.find(id);
      if (it == channels_.end() || options.topics.count(it->second.topic) > 0) return true;
    }
    return false;
  };
  std::vector<std::size_t> order;  // indexes into blocks_
  order.reserve(blocks_.size());
  for (std::size_t i = 0; i < blocks_.size(); ++i) {
    const Block& b = blocks_[i];
    if (b.end_time >= options.start_time && b.start_time <= options.end_time && holds_wanted(b))
      order.push_back(i);
  }
  const bool by_time = options.order == ReadOrder::kLogTime;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const Block& x = blocks_[a];
    const Block& y = blocks_[b];
    if (by_time && x.start_time != y.start_time) return x.start_time < y.start_time;
    return x.offset < y.offset;
  });

  // Per channel id: what a message on it resolves to (refreshed when a chunk adds one).
  struct Route {
    const Channel* channel = nullptr;
    const Schema* schema = nullptr;
    bool wanted = false;
  };
  std::vector<Route> routes;
  auto route = [&](std::uint16_t id) {
    if (routes.size() <= id) routes.resize(std::size_t{id} + 1);
    Route& r = routes[id];
    const auto it = channels_.find(id);
    if (it == channels_.end()) return;
    r.channel = &it->second;
    const auto schema = schemas_.find(it->second.schema_id);
    r.schema = schema != schemas_.end() ? &schema->second : nullptr;
    r.wanted = options.topics.empty() || options.topics.count(it->second.topic) > 0;
  };
  for (const auto& [id, channel] : channels_) route(id);

  // One loaded block: its records and its wanted messages, sorted by log time.
  struct Entry {
    Timestamp log_time;
    std::uint64_t pos;  // record content start within the records
    std::uint64_t size;
  };
  struct Run {
    BlockBuffer buffer;
    const std::uint8_t* records = nullptr;
    std::vector<Entry> entries;
    std::size_t next = 0;
    std::uint64_t offset = 0;  // the block's file offset: tie-break among equal log times
  };
  std::vector<std::unique_ptr<Run>> pool;  // finished runs, reused (buffers keep their capacity)
  std::vector<std::unique_ptr<Run>> active;

  // Loads a block into a run (nullptr and a status on failure; an empty run is returned
  // to the pool and yields nullptr with an ok status).
  auto load = [&](const Block& b, Status& status) -> std::unique_ptr<Run> {
    std::unique_ptr<Run> run;
    if (pool.empty()) {
      run = std::make_unique<Run>();
    } else {
      run = std::move(pool.back());
      pool.pop_back();
    }
    run->entries.clear();
    run->next = 0;
    run->offset = b.offset;
    std::uint64_t size = 0;
    status = LoadBlock(b, run->buffer, run->records, size);
    if (status.ok()) {
      const std::uint8_t* base = run->records;
      std::uint64_t p = 0;
      bool sorted = true;
      Timestamp last = 0;
      while (p < size) {
        if (size - p < wire::kRecordPrefixBytes) {
          status = Status(StatusCode::kMalformed, "record" + At(b.offset) + " block overruns its end");
          break;
        }
        const std::uint8_t op = base[p];
        const std::uint64_t len = wire::LoadU64(base + p + 1);
        p += wire::kRecordPrefixBytes;
        if (len > size - p) {
          status = Status(StatusCode::kMalformed, "record inside the block" + At(b.offset) + " overruns it");
          break;
        }
        if (op == kMessageOp) {
          if (len < wire::kMessagePrefixBytes) {
            status = Status(StatusCode::kMalformed, "message record too short" + At(b.offset));
            break;
          }
          const std::uint16_t channel_id = wire::LoadU16(base + p);
          const Timestamp log_time = wire::LoadU64(base + p + 6);
          if (channel_id >= routes.size() || routes[channel_id].channel == nullptr) {
            ++st.unknown_channel_messages;
          } else if (routes[channel_id].wanted && log_time >= options.start_time &&
                     log_time <= options.end_time) {
            if (log_time < last) sorted = false;
            last = log_time;
            run->entries.push_back({log_time, p, len});
          }
        } else if (op == kSchemaOp || op == kChannelOp) {
          const std::size_t schemas_before = schemas_.size();
          const std::uint16_t added = AddSchemaOrChannel(op, base + p, len);
          if (added != 0) route(added);
          if (schemas_.size() != schemas_before) {
            for (const auto& [id, channel] : channels_) route(id);  // a channel may have waited for it
          }
        }
        p += len;
      }
      if (status.ok() && by_time && !sorted) {
        std::stable_sort(run->entries.begin(), run->entries.end(),
                         [](const Entry& a, const Entry& x) { return a.log_time < x.log_time; });
      }
    }
    if (!status.ok() || run->entries.empty()) {
      pool.push_back(std::move(run));
      return nullptr;
    }
    return run;
  };

  bool stop = false;
  auto emit = [&](const Run& run, const Entry& e) {
    const std::uint8_t* rec = run.records + e.pos;
    Message m;
    m.channel_id = wire::LoadU16(rec);
    m.sequence = wire::LoadU32(rec + 2);
    m.log_time = e.log_time;
    m.publish_time = wire::LoadU64(rec + 14);
    m.data = reinterpret_cast<const std::byte*>(rec + wire::kMessagePrefixBytes);
    m.data_size = static_cast<std::size_t>(e.size - wire::kMessagePrefixBytes);
    const Route& r = routes[m.channel_id];
    ++st.messages;
    if (!callback(MessageView{m, *r.channel, r.schema})) stop = true;
  };

  std::size_t next = 0;
  while (!stop) {
    // Load every block that may hold a message at or before the earliest pending one.
    while (next < order.size()) {
      const Block& b = blocks_[order[next]];
      if (!active.empty()) {
        if (!by_time) break;
        Timestamp head = ~Timestamp{0};
        for (const auto& run : active) head = std::min(head, run->entries[run->next].log_time);
        if (b.start_time > head) break;
      }
      ++next;
      Status s;
      auto run = load(b, s);
      if (!s.ok()) {
        if (!options.skip_corrupt_chunks) return s;
        ++st.chunks_skipped;
        st.errors.push_back(s.ToString());
        continue;
      }
      ++st.chunks_read;
      if (run != nullptr) active.push_back(std::move(run));
    }
    if (active.empty()) break;
    std::size_t pick = 0;
    if (active.size() == 1) {
      // The common case (chunks whose time ranges do not overlap): deliver the run until
      // its next message could be preceded by one in the next block.
      Run& run = *active[0];
      const bool bounded = by_time && next < order.size();
      const Block* nb = bounded ? &blocks_[order[next]] : nullptr;
      while (run.next < run.entries.size() && !stop) {
        const Entry& e = run.entries[run.next];
        if (nb != nullptr &&
            (e.log_time > nb->start_time || (e.log_time == nb->start_time && run.offset > nb->offset))) {
          break;
        }
        ++run.next;
        emit(run, e);
      }
    } else {
      for (std::size_t i = 1; i < active.size(); ++i) {
        const Entry& a = active[i]->entries[active[i]->next];
        const Entry& best = active[pick]->entries[active[pick]->next];
        if (a.log_time < best.log_time ||
            (a.log_time == best.log_time && active[i]->offset < active[pick]->offset)) {
          pick = i;
        }
      }
      Run& run = *active[pick];
      emit(run, run.entries[run.next++]);
    }
    // Retire finished runs (their buffers go back to the pool).
    for (std::size_t i = 0; i < active.size();) {
      if (active[i]->next == active[i]->entries.size()) {
        pool.push_back(std::move(active[i]));
        active.erase(active.begin() + static_cast<std::ptrdiff_t>(i));
      } else {
        ++i;
      }
    }
  }
  return Status::Ok();
}

Result<Attachment> Reader::ReadAttachment(const AttachmentIndex& index) {
  if (input_ == nullptr) return Status(StatusCode::kInvalidArgument, "ReadAttachment before Open()");
  RecordView r;
  std::vector<std::byte> scratch;
  if (Status s = RecordAt(index.offset, scratch, r); !s.ok()) return s;
  if (r.opcode != static_cast<std::uint8_t>(Opcode::kAttachment)) {
    return Status(StatusCode::kMalformed, "no attachment" + At(index.offset));
  }
  Cursor c(r.content, r.length);
  Attachment a;
  std::uint64_t size = 0;
  std::uint32_t crc = 0;
  if (!c.U64(a.log_time) || !c.U64(a.create_time) || !c.String(a.name) || !c.String(a.media_type) ||
      !c.U64(size) || size > c.remaining()) {
    return Status(StatusCode::kMalformed, "malformed attachment" + At(index.offset));
  }
  const auto* data = reinterpret_cast<const std::byte*>(c.here());
  a.data.assign(data, data + size);
  c.Skip(size);
  const std::uint64_t crc_end = c.pos();
  if (!c.U32(crc)) return Status(StatusCode::kMalformed, "attachment" + At(index.offset) + " has no CRC");
  if (crc != 0 && Crc32(r.content, static_cast<std::size_t>(crc_end)) != crc) {
    return Status(StatusCode::kCrcMismatch, "attachment '" + a.name + "'" + At(index.offset));
  }
  return a;
}

Status Reader::Verify() {
  if (input_ == nullptr) return Status(StatusCode::kInvalidArgument, "Verify before a successful Open()");
  Status first;
  auto note = [&](const Status& s) {
    if (first.ok() && !s.ok()) first = s;
  };
  // Data section CRC: from the file start (magic included) up to the Data End record.
  std::uint64_t data_end = data_end_offset_;
  if (used_summary_ && summary_start_ >= 13) {
    const std::uint64_t candidate = summary_start_ - 13;
    const std::uint8_t* p = nullptr;
    if (Fetch(candidate, 13, io_, p).ok() && p[0] == static_cast<std::uint8_t>(Opcode::kDataEnd) &&
        wire::LoadU64(p + 1) == 4) {
      data_end = candidate;
      data_crc_ = wire::LoadU32(p + 9);
    }
  }
  if (data_end != 0 && data_crc_ != 0) {
    Crc32Accumulator acc;
    constexpr std::uint64_t kPiece = 1 << 20;
    for (std::uint64_t off = 0; off < data_end && first.ok(); off += kPiece) {
      const std::uint64_t n = std::min(kPiece, data_end - off);
      const std::uint8_t* p = nullptr;
      const Status s = Fetch(off, n, io_, p);
      note(s);
      if (s.ok()) acc.Update(p, static_cast<std::size_t>(n));
    }
    if (first.ok() && acc.Value() != data_crc_) {
      note(Status(StatusCode::kCrcMismatch, "data section CRC is " + std::to_string(acc.Value()) +
                                                ", Data End says " + std::to_string(data_crc_)));
    }
  } else if (data_end == 0) {
    note(Status(StatusCode::kTruncated, "no Data End record: cannot check the data section CRC"));
  }
  if (complete_ && summary_start_ != 0 && summary_crc_ != 0 && summary_start_ <= footer_offset_) {
    const std::uint64_t n = footer_offset_ + 25 - summary_start_;
    const std::uint8_t* p = nullptr;
    if (n > options_.max_record_bytes) {
      note(Status(StatusCode::kMalformed, "summary above the size cap"));
    } else if (Status s = Fetch(summary_start_, n, io_, p); !s.ok()) {
      note(s);
    } else if (Crc32(p, static_cast<std::size_t>(n)) != summary_crc_) {
      note(Status(StatusCode::kCrcMismatch, "summary CRC does not match the footer"));
    }
  }
  BlockBuffer buffer;
  for (const Block& b : blocks_) {
    const std::uint8_t* records = nullptr;
    std::uint64_t size = 0;
    if (b.is_chunk) note(LoadBlock(b, buffer, records, size));
  }
  for (const AttachmentIndex& ai : attachment_indexes_) {
    auto a = ReadAttachment(ai);
    if (!a.ok()) note(a.status());
  }
  return first;
}

}  // namespace rover::mcap
