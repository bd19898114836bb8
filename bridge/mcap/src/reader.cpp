#include "rover/mcap/reader.hpp"

#include <algorithm>
#include <queue>

#include "compression.hpp"
#include "rover/mcap/crc32.hpp"
#include "wire.hpp"

namespace rover::mcap {

using wire::Cursor;

namespace {

std::string At(std::uint64_t offset) { return " at offset " + std::to_string(offset); }

const std::uint8_t* U8(const std::vector<std::byte>& v) { return reinterpret_cast<const std::uint8_t*>(v.data()); }

}  // namespace

void Reader::Clear() {
  *this = Reader();
}

Status Reader::Open(const std::string& path, const ReaderOptions& options) {
  auto file = FileReadable::Open(path);
  if (!file.ok()) return file.status();
  return Open(std::shared_ptr<IReadable>(std::move(file).value()), options);
}

Status Reader::ReadRecordAt(std::uint64_t offset, std::uint8_t& opcode, std::vector<std::uint8_t>& content) {
  if (offset > file_size_ || file_size_ - offset < wire::kRecordPrefixBytes) {
    return Status(StatusCode::kTruncated, "record header" + At(offset) + " runs past the end of the file (" +
                                              std::to_string(file_size_) + " bytes)");
  }
  if (Status s = input_->Read(offset, wire::kRecordPrefixBytes, io_); !s.ok()) return s;
  opcode = U8(io_)[0];
  const std::uint64_t length = wire::LoadU64(U8(io_) + 1);
  const std::uint64_t remaining = file_size_ - offset - wire::kRecordPrefixBytes;
  if (length > remaining) {
    return Status(StatusCode::kTruncated, "record (opcode 0x" + std::to_string(opcode) + ")" + At(offset) +
                                              " declares " + std::to_string(length) + " bytes but only " +
                                              std::to_string(remaining) + " remain");
  }
  if (length > options_.max_record_bytes) {
    return Status(StatusCode::kMalformed, "record" + At(offset) + " declares " + std::to_string(length) +
                                              " bytes, above the " + std::to_string(options_.max_record_bytes) +
                                              "-byte cap");
  }
  if (Status s = input_->Read(offset + wire::kRecordPrefixBytes, length, io_); !s.ok()) return s;
  content.assign(U8(io_), U8(io_) + io_.size());
  return Status::Ok();
}

void Reader::AddSchemaOrChannel(std::uint8_t opcode, const std::uint8_t* data, std::uint64_t size) {
  if (opcode == static_cast<std::uint8_t>(Opcode::kSchema)) {
    Schema s;
    if (!wire::ParseSchema(Cursor(data, size), s)) {
      warnings_.push_back("malformed schema record skipped");
    } else if (s.id != 0) {  // id 0 is invalid per spec: ignored
      schemas_.emplace(s.id, std::move(s));
    }
  } else {
    Channel c;
    if (!wire::ParseChannel(Cursor(data, size), c)) {
      warnings_.push_back("malformed channel record skipped");
    } else {
      channels_.emplace(c.id, std::move(c));
    }
  }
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
  if (file_size_ < kMagic.size()) {
    return Status(StatusCode::kBadMagic, "file is " + std::to_string(file_size_) + " bytes, shorter than the magic");
  }
  if (Status s = input_->Read(0, kMagic.size(), io_); !s.ok()) return s;
  if (!std::equal(kMagic.begin(), kMagic.end(), U8(io_))) {
    return Status(StatusCode::kBadMagic, "the file does not start with the MCAP v0 magic");
  }
  std::uint8_t op = 0;
  std::vector<std::uint8_t> content;
  valid_data_end_ = kMagic.size();
  if (Status s = ReadRecordAt(kMagic.size(), op, content); !s.ok()) {
    warnings_.push_back("no complete header record: " + s.ToString());
    return Status::Ok();
  }
  if (op != static_cast<std::uint8_t>(Opcode::kHeader)) {
    return Status(StatusCode::kMalformed, "the first record is opcode " + std::to_string(op) + ", not a Header");
  }
  if (!wire::ParseHeader(Cursor(content.data(), content.size()), header_)) {
    warnings_.push_back("malformed header record");
  }
  const std::uint64_t header_end = kMagic.size() + wire::kRecordPrefixBytes + content.size();
  valid_data_end_ = header_end;

  // Footer + magic at the very end.
  if (file_size_ >= header_end + wire::kFooterRecordBytes + kMagic.size()) {
    const std::uint64_t footer_offset = file_size_ - kMagic.size() - wire::kFooterRecordBytes;
    if (Status s = input_->Read(footer_offset, wire::kFooterRecordBytes + kMagic.size(), io_); s.ok()) {
      const std::uint8_t* p = U8(io_);
      if (p[0] == static_cast<std::uint8_t>(Opcode::kFooter) && wire::LoadU64(p + 1) == 20 &&
          std::equal(kMagic.begin(), kMagic.end(), p + wire::kFooterRecordBytes)) {
        complete_ = true;
        footer_offset_ = footer_offset;
        summary_start_ = wire::LoadU64(p + 9);
        const std::uint64_t summary_offset_start = wire::LoadU64(p + 17);
        summary_crc_ = wire::LoadU32(p + 25);
        if (!options_.force_scan && summary_start_ != 0) {
          const Status st = ReadSummary(summary_start_, footer_offset, summary_crc_, summary_offset_start);
          if (st.ok()) {
            used_summary_ = true;
            valid_data_end_ = file_size_;
            return Status::Ok();
          }
          warnings_.push_back("summary unusable, scanning the file instead: " + st.ToString());
        }
      }
    }
  }
  if (!complete_) warnings_.push_back("no footer: the file is unfinished or truncated; scanning it");
  // The scan starts from a clean index (a half-read summary may have left entries).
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

Status Reader::ReadSummary(std::uint64_t summary_start, std::uint64_t footer_offset, std::uint32_t summary_crc,
                           std::uint64_t summary_offset_start) {
  if (summary_start < valid_data_end_ || summary_start > footer_offset) {
    return Status(StatusCode::kMalformed, "footer's summary_start " + std::to_string(summary_start) +
                                              " lies outside the file's data");
  }
  // The CRC covers the summary through the footer's summary_offset_start field.
  const std::uint64_t crc_end = footer_offset + 1 + 8 + 8 + 8;
  if (crc_end - summary_start > options_.max_record_bytes) {
    return Status(StatusCode::kMalformed, "summary of " + std::to_string(crc_end - summary_start) +
                                              " bytes is above the cap");
  }
  std::vector<std::byte> bytes;
  if (Status s = input_->Read(summary_start, crc_end - summary_start, bytes); !s.ok()) return s;
  if (summary_crc != 0) {
    const std::uint32_t actual = Crc32(bytes.data(), bytes.size());
    if (actual != summary_crc) {
      return Status(StatusCode::kCrcMismatch, "summary CRC is " + std::to_string(actual) + ", footer says " +
                                                  std::to_string(summary_crc));
    }
  }
  std::uint64_t end = footer_offset;
  if (summary_offset_start != 0 && summary_offset_start >= summary_start && summary_offset_start <= footer_offset) {
    end = summary_offset_start;
  }
  Cursor c(U8(bytes), end - summary_start);
  bool have_stats = false;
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
      case Opcode::kChannel:
        AddSchemaOrChannel(op, c.here(), len);
        break;
      case Opcode::kChunkIndex: {
        ChunkIndex ci;
        ok = wire::ParseChunkIndex(body, ci);
        if (ok && (ci.chunk_start_offset < valid_data_end_ || ci.chunk_start_offset > summary_start ||
                   ci.chunk_length > summary_start - ci.chunk_start_offset)) {
          return Status(StatusCode::kMalformed, "chunk index" + At(record_offset) + " points outside the data");
        }
        if (ok) chunk_indexes_.push_back(std::move(ci));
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
      default:
        break;  // summary offsets and unknown opcodes: skipped, as the spec says
    }
    if (!ok) return Status(StatusCode::kMalformed, "malformed summary record (opcode " + std::to_string(op) + ")" +
                                                       At(record_offset));
    c.Skip(len);
  }
  if (chunk_indexes_.empty() && (!have_stats || statistics_.message_count > 0)) {
    return Status(StatusCode::kUnsupported, "summary has no chunk indexes (unchunked file)");
  }
  for (const ChunkIndex& ci : chunk_indexes_) {
    blocks_.push_back({ci.message_start_time, ci.message_end_time, ci.chunk_start_offset, ci.chunk_length, true});
  }
  for (const MetadataIndex& mi : metadata_indexes_) {
    std::uint8_t op = 0;
    std::vector<std::uint8_t> content;
    Metadata m;
    if (!ReadRecordAt(mi.offset, op, content).ok() || op != static_cast<std::uint8_t>(Opcode::kMetadata) ||
        !wire::ParseMetadata(Cursor(content.data(), content.size()), m)) {
      warnings_.push_back("metadata index '" + mi.name + "' points to no metadata record");
      continue;
    }
    metadata_.push_back(std::move(m));
  }
  if (!have_stats) warnings_.push_back("summary has no statistics record");
  return Status::Ok();
}

Status Reader::ParseChunkHeader(const std::vector<std::uint8_t>& content, std::uint64_t offset, ChunkIndex& ci,
                                std::uint64_t& records_pos, std::uint32_t& crc) const {
  Cursor c(content.data(), content.size());
  std::uint64_t records_len = 0;
  if (!c.U64(ci.message_start_time) || !c.U64(ci.message_end_time) || !c.U64(ci.uncompressed_size) ||
      !c.U32(crc) || !c.String(ci.compression) || !c.U64(records_len) || records_len > c.remaining()) {
    return Status(StatusCode::kMalformed, "chunk" + At(offset) + " has a malformed header");
  }
  if (ci.uncompressed_size > options_.max_record_bytes) {
    return Status(StatusCode::kMalformed, "chunk" + At(offset) + " declares " + std::to_string(ci.uncompressed_size) +
                                              " uncompressed bytes, above the cap");
  }
  records_pos = c.pos();
  ci.compressed_size = records_len;
  ci.chunk_start_offset = offset;
  ci.chunk_length = wire::kRecordPrefixBytes + content.size();
  return Status::Ok();
}

Status Reader::LoadChunk(const Block& block, std::vector<std::uint8_t>& records) {
  std::uint8_t op = 0;
  std::vector<std::uint8_t> content;
  if (Status s = ReadRecordAt(block.offset, op, content); !s.ok()) return s;
  if (op != static_cast<std::uint8_t>(Opcode::kChunk)) {
    return Status(StatusCode::kMalformed, "expected a chunk" + At(block.offset) + ", found opcode " + std::to_string(op));
  }
  ChunkIndex ci;
  std::uint64_t pos = 0;
  std::uint32_t crc = 0;
  if (Status s = ParseChunkHeader(content, block.offset, ci, pos, crc); !s.ok()) return s;
  if (Status s = Decompress(ci.compression, content.data() + pos, static_cast<std::size_t>(ci.compressed_size),
                            ci.uncompressed_size, records);
      !s.ok()) {
    return Status(s.code(), "chunk" + At(block.offset) + ": " + s.message());
  }
  if (options_.verify_chunk_crcs && crc != 0) {
    const std::uint32_t actual = Crc32(records.data(), records.size());
    if (actual != crc) {
      return Status(StatusCode::kCrcMismatch, "chunk" + At(block.offset) + ": records CRC is " +
                                                  std::to_string(actual) + ", chunk says " + std::to_string(crc));
    }
  }
  return Status::Ok();
}

Status Reader::Scan() {
  std::uint64_t pos = valid_data_end_;
  bool in_summary = false;
  std::map<std::uint16_t, std::uint64_t> counts;
  auto note_time = [&](Timestamp t) {
    if (statistics_.message_count == 0 || t < statistics_.message_start_time) statistics_.message_start_time = t;
    if (statistics_.message_count == 0 || t > statistics_.message_end_time) statistics_.message_end_time = t;
    ++statistics_.message_count;
  };
  std::vector<std::uint8_t> content;
  std::vector<std::uint8_t> records;
  while (true) {
    if (pos == file_size_) {
      if (!complete_) warnings_.push_back("the file ends after " + std::to_string(pos) + " bytes without a footer");
      break;
    }
    std::uint8_t op = 0;
    if (Status s = ReadRecordAt(pos, op, content); !s.ok()) {
      warnings_.push_back("torn tail: " + s.ToString() + "; " + std::to_string(file_size_ - pos) +
                          " bytes after the last intact record are ignored");
      break;
    }
    const std::uint64_t record_length = wire::kRecordPrefixBytes + content.size();
    const Cursor body(content.data(), content.size());
    if (in_summary) {
      if (op == static_cast<std::uint8_t>(Opcode::kFooter)) {
        if (pos + record_length + kMagic.size() == file_size_) valid_data_end_ = file_size_;
        break;
      }
      pos += record_length;
      continue;
    }
    switch (static_cast<Opcode>(op)) {
      case Opcode::kSchema:
      case Opcode::kChannel:
        AddSchemaOrChannel(op, content.data(), content.size());
        break;
      case Opcode::kMessage: {
        Cursor c = body;
        std::uint16_t channel_id = 0;
        std::uint32_t sequence = 0;
        Timestamp log_time = 0;
        if (!c.U16(channel_id) || !c.U32(sequence) || !c.U64(log_time)) {
          warnings_.push_back("malformed message record" + At(pos) + " skipped");
          break;
        }
        blocks_.push_back({log_time, log_time, pos, record_length, false});
        note_time(log_time);
        ++counts[channel_id];
        break;
      }
      case Opcode::kChunk: {
        ChunkIndex ci;
        std::uint64_t records_pos = 0;
        std::uint32_t crc = 0;
        if (Status s = ParseChunkHeader(content, pos, ci, records_pos, crc); !s.ok()) {
          warnings_.push_back(s.ToString());
          break;
        }
        chunk_indexes_.push_back(ci);
        blocks_.push_back({ci.message_start_time, ci.message_end_time, pos, record_length, true});
        ++statistics_.chunk_count;
        Status s = Decompress(ci.compression, content.data() + records_pos,
                              static_cast<std::size_t>(ci.compressed_size), ci.uncompressed_size, records);
        if (s.ok() && options_.verify_chunk_crcs && crc != 0 && Crc32(records.data(), records.size()) != crc) {
          s = Status(StatusCode::kCrcMismatch, "records CRC does not match");
        }
        if (!s.ok()) {
          warnings_.push_back("chunk" + At(pos) + ": " + s.ToString());
          break;
        }
        Cursor r(records.data(), records.size());
        while (r.remaining() > 0) {
          std::uint8_t rop = 0;
          std::uint64_t rlen = 0;
          if (!r.U8(rop) || !r.U64(rlen) || rlen > r.remaining()) {
            warnings_.push_back("chunk" + At(pos) + ": inner record overruns the chunk");
            break;
          }
          if (rop == static_cast<std::uint8_t>(Opcode::kSchema) || rop == static_cast<std::uint8_t>(Opcode::kChannel)) {
            AddSchemaOrChannel(rop, r.here(), rlen);
          } else if (rop == static_cast<std::uint8_t>(Opcode::kMessage) && rlen >= wire::kMessagePrefixBytes) {
            note_time(wire::LoadU64(r.here() + 6));
            ++counts[wire::LoadU16(r.here())];
          }
          r.Skip(rlen);
        }
        break;
      }
      case Opcode::kAttachment: {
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
      default:
        break;  // message indexes (rebuilt from chunks), unknown opcodes: skipped per spec
    }
    if (op == static_cast<std::uint8_t>(Opcode::kFooter)) break;
    pos += record_length;
    if (!in_summary || op == static_cast<std::uint8_t>(Opcode::kDataEnd)) valid_data_end_ = pos;
  }
  statistics_.schema_count = static_cast<std::uint16_t>(std::min<std::size_t>(schemas_.size(), 0xFFFF));
  statistics_.channel_count = static_cast<std::uint32_t>(channels_.size());
  statistics_.attachment_count = static_cast<std::uint32_t>(attachment_indexes_.size());
  statistics_.metadata_count = static_cast<std::uint32_t>(metadata_.size());
  statistics_.channel_message_counts = std::move(counts);
  return Status::Ok();
}

Status Reader::ReadMessages(const ReadMessagesOptions& options, const MessageCallback& callback,
                            ReadMessagesStats* stats) {
  if (input_ == nullptr) return Status(StatusCode::kInvalidArgument, "ReadMessages before a successful Open()");
  ReadMessagesStats local;
  ReadMessagesStats& st = stats != nullptr ? *stats : local;
  st = ReadMessagesStats{};

  std::vector<Block> blocks;
  for (const Block& b : blocks_) {
    if (b.end_time >= options.start_time && b.start_time <= options.end_time) blocks.push_back(b);
  }
  std::stable_sort(blocks.begin(), blocks.end(), [](const Block& a, const Block& b) {
    return a.start_time != b.start_time ? a.start_time < b.start_time : a.offset < b.offset;
  });

  struct Buffer {
    std::vector<std::uint8_t> bytes;
    std::size_t pending = 0;
  };
  struct Pending {
    Timestamp log_time;
    std::uint64_t block_offset;  // with pos: file order, the tie-break for equal times
    std::size_t buffer;
    std::uint64_t pos;   // record content start within the buffer
    std::uint64_t size;  // record content size
  };
  auto later = [](const Pending& a, const Pending& b) {
    if (a.log_time != b.log_time) return a.log_time > b.log_time;
    return a.block_offset != b.block_offset ? a.block_offset > b.block_offset : a.pos > b.pos;
  };
  std::priority_queue<Pending, std::vector<Pending>, decltype(later)> heap(later);
  std::vector<std::unique_ptr<Buffer>> buffers;

  auto wanted = [&](std::uint16_t channel_id) {
    if (options.topics.empty()) return true;
    const auto it = channels_.find(channel_id);
    return it != channels_.end() && options.topics.count(it->second.topic) > 0;
  };

  // Pushes the wanted messages of one buffer of records; a framing error fails the block.
  auto push_records = [&](std::size_t index, std::uint64_t block_offset, bool whole_record_is_message) -> Status {
    Buffer& buf = *buffers[index];
    Cursor r(buf.bytes.data(), buf.bytes.size());
    while (r.remaining() > 0) {
      std::uint8_t op = static_cast<std::uint8_t>(Opcode::kMessage);
      std::uint64_t len = r.remaining();
      if (!whole_record_is_message && (!r.U8(op) || !r.U64(len) || len > r.remaining())) {
        return Status(StatusCode::kMalformed, "record inside a chunk overruns it");
      }
      const std::uint64_t pos = r.pos();
      if (op == static_cast<std::uint8_t>(Opcode::kSchema) || op == static_cast<std::uint8_t>(Opcode::kChannel)) {
        AddSchemaOrChannel(op, r.here(), len);
      } else if (op == static_cast<std::uint8_t>(Opcode::kMessage)) {
        if (len < wire::kMessagePrefixBytes) return Status(StatusCode::kMalformed, "message record too short");
        const std::uint16_t channel_id = wire::LoadU16(r.here());
        const Timestamp log_time = wire::LoadU64(r.here() + 6);
        if (channels_.count(channel_id) == 0) {
          return Status(StatusCode::kMalformed, "message on unknown channel " + std::to_string(channel_id));
        }
        if (wanted(channel_id) && log_time >= options.start_time && log_time <= options.end_time) {
          heap.push({log_time, block_offset, index, pos, len});
          ++buf.pending;
        }
      }
      r.Skip(len);
    }
    return Status::Ok();
  };

  std::size_t next = 0;
  while (true) {
    while (next < blocks.size() && (heap.empty() || blocks[next].start_time <= heap.top().log_time)) {
      const Block& b = blocks[next++];
      auto buf = std::make_unique<Buffer>();
      Status s;
      if (b.is_chunk) {
        s = LoadChunk(b, buf->bytes);
      } else {
        std::uint8_t op = 0;
        s = ReadRecordAt(b.offset, op, buf->bytes);
      }
      if (s.ok()) {
        buffers.push_back(std::move(buf));
        s = push_records(buffers.size() - 1, b.offset, !b.is_chunk);
      }
      if (!s.ok()) {
        if (!options.skip_corrupt_chunks) return s;
        ++st.chunks_skipped;
        st.errors.push_back(s.ToString());
        continue;
      }
      ++st.chunks_read;
    }
    if (heap.empty()) break;
    const Pending p = heap.top();
    heap.pop();
    Buffer& buf = *buffers[p.buffer];
    const std::uint8_t* rec = buf.bytes.data() + p.pos;
    Message m;
    m.channel_id = wire::LoadU16(rec);
    m.sequence = wire::LoadU32(rec + 2);
    m.log_time = wire::LoadU64(rec + 6);
    m.publish_time = wire::LoadU64(rec + 14);
    m.data = reinterpret_cast<const std::byte*>(rec + wire::kMessagePrefixBytes);
    m.data_size = static_cast<std::size_t>(p.size - wire::kMessagePrefixBytes);
    const Channel& channel = channels_.at(m.channel_id);
    const auto schema_it = schemas_.find(channel.schema_id);
    const Schema* schema = schema_it != schemas_.end() ? &schema_it->second : nullptr;
    ++st.messages;
    const bool go_on = callback(MessageView{m, channel, schema});
    if (--buf.pending == 0) {
      buf.bytes.clear();
      buf.bytes.shrink_to_fit();
    }
    if (!go_on) break;
  }
  return Status::Ok();
}

Result<Attachment> Reader::ReadAttachment(const AttachmentIndex& index) {
  if (input_ == nullptr) return Status(StatusCode::kInvalidArgument, "ReadAttachment before Open()");
  std::uint8_t op = 0;
  std::vector<std::uint8_t> content;
  if (Status s = ReadRecordAt(index.offset, op, content); !s.ok()) return s;
  if (op != static_cast<std::uint8_t>(Opcode::kAttachment)) {
    return Status(StatusCode::kMalformed, "no attachment" + At(index.offset));
  }
  Cursor c(content.data(), content.size());
  Attachment a;
  std::uint64_t size = 0;
  std::uint32_t crc = 0;
  if (!c.U64(a.log_time) || !c.U64(a.create_time) || !c.String(a.name) || !c.String(a.media_type) || !c.U64(size) ||
      size > c.remaining()) {
    return Status(StatusCode::kMalformed, "malformed attachment" + At(index.offset));
  }
  const auto* data = reinterpret_cast<const std::byte*>(c.here());
  a.data.assign(data, data + size);
  c.Skip(size);
  const std::uint64_t crc_end = c.pos();
  if (!c.U32(crc)) return Status(StatusCode::kMalformed, "attachment" + At(index.offset) + " has no CRC");
  if (crc != 0 && Crc32(content.data(), static_cast<std::size_t>(crc_end)) != crc) {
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
    if (input_->Read(candidate, 13, io_).ok() && U8(io_)[0] == static_cast<std::uint8_t>(Opcode::kDataEnd) &&
        wire::LoadU64(U8(io_) + 1) == 4) {
      data_end = candidate;
      data_crc_ = wire::LoadU32(U8(io_) + 9);
    }
  }
  if (data_end != 0 && data_crc_ != 0) {
    Crc32Accumulator acc;
    constexpr std::uint64_t kPiece = 1 << 20;
    for (std::uint64_t off = 0; off < data_end && first.ok(); off += kPiece) {
      const std::uint64_t n = std::min(kPiece, data_end - off);
      const Status s = input_->Read(off, n, io_);
      note(s);
      if (s.ok()) acc.Update(io_.data(), io_.size());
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
    if (n > options_.max_record_bytes) {
      note(Status(StatusCode::kMalformed, "summary above the size cap"));
    } else if (Status s = input_->Read(summary_start_, n, io_); !s.ok()) {
      note(s);
    } else if (Crc32(io_.data(), io_.size()) != summary_crc_) {
      note(Status(StatusCode::kCrcMismatch, "summary CRC does not match the footer"));
    }
  }
  std::vector<std::uint8_t> records;
  for (const Block& b : blocks_) {
    if (b.is_chunk) note(LoadChunk(b, records));
  }
  for (const AttachmentIndex& ai : attachment_indexes_) {
    auto a = ReadAttachment(ai);
    if (!a.ok()) note(a.status());
  }
  return first;
}

}  // namespace rover::mcap
