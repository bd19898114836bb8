#include "rover/mcap/writer.hpp"

#include <algorithm>

#include "compression.hpp"
#include "wire.hpp"

namespace rover::mcap {

using wire::Bytes;

Writer::Writer() = default;

Writer::~Writer() {
  if (IsOpen()) (void)Close();
}

void Writer::Reset() {
  output_.reset();
  compressor_.reset();
  offset_ = 0;
  data_crc_.Reset();
  summary_crc_.Reset();
  in_summary_ = false;
  schemas_.clear();
  channels_.clear();
  chunk_indexes_.clear();
  attachment_indexes_.clear();
  metadata_indexes_.clear();
  stats_ = Statistics{};
  chunk_.clear();
  chunk_message_index_.clear();
  chunk_channels_.clear();
  channel_known_.clear();
  chunk_start_time_ = 0;
  chunk_end_time_ = 0;
  chunk_has_messages_ = false;
}

Status Writer::Open(const std::string& path, const WriterOptions& options) {
  auto file = FileWritable::Create(path);
  if (!file.ok()) return file.status();
  return Open(std::move(file).value(), options);
}

Status Writer::Open(std::unique_ptr<IWritable> output, const WriterOptions& options) {
  if (IsOpen()) return Status(StatusCode::kInvalidArgument, "writer is already open; Close() it first");
  if (output == nullptr) return Status(StatusCode::kInvalidArgument, "null output");
  Reset();
  options_ = options;
  output_ = std::move(output);
  closed_output_.reset();
  compressor_ = std::make_unique<Compressor>(options_.compression, options_.compression_level);
  chunk_.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(options_.chunk_size_bytes, 64u << 20)) +
                 4096);
  Bytes b(kMagic.begin(), kMagic.end());
  Bytes content;
  wire::SerializeHeader(content, Header{options_.profile, options_.library});
  wire::AppendRecord(b, Opcode::kHeader, content);
  return WriteRaw(b);
}

Status Writer::WriteRaw(const std::uint8_t* data, std::size_t size) {
  if (options_.crcs) (in_summary_ ? summary_crc_ : data_crc_).Update(data, size);
  const Status s = output_->Write(reinterpret_cast<const std::byte*>(data), size);
  if (s.ok()) offset_ += size;
  return s;
}

Status Writer::WriteRecordToData(const Bytes& record) {
  // Schema, Channel and Message records go into the open chunk when chunking, so each
  // chunk carries the definitions its messages need first.
  if (options_.chunked) {
    chunk_.insert(chunk_.end(), record.begin(), record.end());
    return Status::Ok();
  }
  return WriteRaw(record);
}

Result<std::uint16_t> Writer::AddSchema(const Schema& schema) {
  if (!IsOpen()) return Status(StatusCode::kInvalidArgument, "AddSchema on a closed writer");
  Schema s = schema;
  if (s.id != 0) {
    for (const Schema& existing : schemas_) {
      if (existing.id != s.id) continue;
      if (existing.name == s.name && existing.encoding == s.encoding && existing.data == s.data) return s.id;
      return Status(StatusCode::kInvalidArgument,
                    "schema id " + std::to_string(s.id) + " already holds '" + existing.name + "'");
    }
  } else {
    std::uint16_t max_id = 0;
    for (const Schema& existing : schemas_) {
      if (existing.name == s.name && existing.encoding == s.encoding && existing.data == s.data)
        return existing.id;
      max_id = std::max(max_id, existing.id);
    }
    if (max_id == 0xFFFF) return Status(StatusCode::kInvalidArgument, "no schema ids left");
    s.id = static_cast<std::uint16_t>(max_id + 1);
  }
  Bytes content;
  wire::SerializeSchema(content, s);
  Bytes record;
  wire::AppendRecord(record, Opcode::kSchema, content);
  if (Status st = WriteRecordToData(record); !st.ok()) return st;
  schemas_.push_back(s);
  stats_.schema_count = static_cast<std::uint16_t>(schemas_.size());
  return s.id;
}

Result<std::uint16_t> Writer::AddChannel(const Channel& channel) {
  if (!IsOpen()) return Status(StatusCode::kInvalidArgument, "AddChannel on a closed writer");
  Channel c = channel;
  if (c.schema_id != 0 &&
      std::none_of(schemas_.begin(), schemas_.end(), [&](const Schema& s) { return s.id == c.schema_id; })) {
    return Status(StatusCode::kInvalidArgument,
                  "channel '" + c.topic + "' refers to unknown schema id " + std::to_string(c.schema_id));
  }
  std::uint16_t max_id = 0;
  for (const Channel& existing : channels_) {
    if (c.id != 0 && existing.id == c.id) {
      if (existing.topic == c.topic && existing.schema_id == c.schema_id &&
          existing.message_encoding == c.message_encoding && existing.metadata == c.metadata) {
        return c.id;
      }
      return Status(StatusCode::kInvalidArgument,
                    "channel id " + std::to_string(c.id) + " already holds '" + existing.topic + "'");
    }
    max_id = std::max(max_id, existing.id);
  }
  if (c.id == 0) {
    // Ids start at 1 like schema ids (0 is a valid channel id, but a 1-based count is
    // easier to read in dumps).
    if (max_id == 0xFFFF) return Status(StatusCode::kInvalidArgument, "no channel ids left");
    c.id = static_cast<std::uint16_t>(max_id + 1);
  }
  Bytes content;
  wire::SerializeChannel(content, c);
  Bytes record;
  wire::AppendRecord(record, Opcode::kChannel, content);
  if (Status st = WriteRecordToData(record); !st.ok()) return st;
  channels_.push_back(c);
  if (chunk_message_index_.size() <= c.id) {
    chunk_message_index_.resize(std::size_t{c.id} + 1);
    channel_known_.resize(std::size_t{c.id} + 1, false);
  }
  channel_known_[c.id] = true;
  stats_.channel_count = static_cast<std::uint32_t>(channels_.size());
  return c.id;
}

Status Writer::Write(const Message& m) {
  if (!IsOpen()) return Status(StatusCode::kInvalidArgument, "Write on a closed writer");
  if (m.channel_id >= channel_known_.size() || !channel_known_[m.channel_id]) {
    return Status(StatusCode::kInvalidArgument,
                  "message on unknown channel id " + std::to_string(m.channel_id));
  }
  if (m.data_size > 0 && m.data == nullptr)
    return Status(StatusCode::kInvalidArgument, "message data is null");
  const std::uint64_t content_size = wire::kMessagePrefixBytes + m.data_size;
  Bytes* dst = options_.chunked ? &chunk_ : &scratch_;
  if (!options_.chunked) scratch_.clear();
  const std::size_t record_offset = dst->size();
  dst->resize(record_offset + wire::kRecordPrefixBytes + wire::kMessagePrefixBytes);
  std::uint8_t* p = dst->data() + record_offset;
  p[0] = static_cast<std::uint8_t>(Opcode::kMessage);
  wire::StoreU64(p + 1, content_size);
  wire::StoreU16(p + 9, m.channel_id);
  wire::StoreU32(p + 11, m.sequence);
  wire::StoreU64(p + 15, m.log_time);
  wire::StoreU64(p + 23, m.publish_time);
  const auto* data = reinterpret_cast<const std::uint8_t*>(m.data);
  dst->insert(dst->end(), data, data + m.data_size);

  if (stats_.message_count == 0 || m.log_time < stats_.message_start_time)
    stats_.message_start_time = m.log_time;
  if (stats_.message_count == 0 || m.log_time > stats_.message_end_time) stats_.message_end_time = m.log_time;
  ++stats_.message_count;
  ++stats_.channel_message_counts[m.channel_id];

  if (!options_.chunked) return WriteRaw(scratch_);

  if (!chunk_has_messages_ || m.log_time < chunk_start_time_) chunk_start_time_ = m.log_time;
  if (!chunk_has_messages_ || m.log_time > chunk_end_time_) chunk_end_time_ = m.log_time;
  chunk_has_messages_ = true;
  if (options_.message_indexes) {
    auto& index = chunk_message_index_[m.channel_id];
    if (index.empty()) chunk_channels_.push_back(m.channel_id);
    index.emplace_back(m.log_time, record_offset);
  }
  if (chunk_.size() >= options_.chunk_size_bytes) return CloseChunk();
  return Status::Ok();
}

Status Writer::CloseChunk() {
  if (!options_.chunked || chunk_.empty()) return Status::Ok();
  const std::uint32_t crc = options_.crcs ? Crc32(chunk_.data(), chunk_.size()) : 0;
  if (Status s = compressor_->Compress(chunk_.data(), chunk_.size(), compressed_); !s.ok()) return s;

  ChunkIndex index;
  index.message_start_time = chunk_has_messages_ ? chunk_start_time_ : 0;
  index.message_end_time = chunk_has_messages_ ? chunk_end_time_ : 0;
  index.chunk_start_offset = offset_;
  index.compression = CompressionName(options_.compression);
  index.compressed_size = compressed_.size();
  index.uncompressed_size = chunk_.size();

  Bytes head;
  const std::uint64_t content_size = 8 + 8 + 8 + 4 + 4 + index.compression.size() + 8 + compressed_.size();
  wire::PutU8(head, static_cast<std::uint8_t>(Opcode::kChunk));
  wire::PutU64(head, content_size);
  wire::PutU64(head, index.message_start_time);
  wire::PutU64(head, index.message_end_time);
  wire::PutU64(head, index.uncompressed_size);
  wire::PutU32(head, crc);
  wire::PutString(head, index.compression);
  wire::PutU64(head, compressed_.size());
  if (Status s = WriteRaw(head); !s.ok()) return s;
  if (Status s = WriteRaw(compressed_); !s.ok()) return s;
  index.chunk_length = offset_ - index.chunk_start_offset;

  const std::uint64_t indexes_start = offset_;
  if (options_.message_indexes) {
    std::sort(chunk_channels_.begin(), chunk_channels_.end());
    Bytes rec;
    for (const std::uint16_t channel_id : chunk_channels_) {
      auto& entries = chunk_message_index_[channel_id];
      rec.clear();
      wire::PutU8(rec, static_cast<std::uint8_t>(Opcode::kMessageIndex));
      wire::PutU64(rec, 2 + 4 + entries.size() * 16);
      wire::PutU16(rec, channel_id);
      wire::PutU32(rec, static_cast<std::uint32_t>(entries.size() * 16));
      for (const auto& [time, offset] : entries) {
        wire::PutU64(rec, time);
        wire::PutU64(rec, offset);
      }
      index.message_index_offsets[channel_id] = offset_;
      if (Status s = WriteRaw(rec); !s.ok()) return s;
      entries.clear();
    }
  }
  index.message_index_length = offset_ - indexes_start;
  chunk_channels_.clear();
  chunk_indexes_.push_back(std::move(index));
  ++stats_.chunk_count;
  chunk_.clear();
  chunk_has_messages_ = false;
  return Status::Ok();
}

Status Writer::WriteMetadata(const Metadata& metadata) {
  if (!IsOpen()) return Status(StatusCode::kInvalidArgument, "WriteMetadata on a closed writer");
  // Metadata records live in the data section, not in chunks.
  if (Status s = CloseChunk(); !s.ok()) return s;
  Bytes content;
  wire::SerializeMetadata(content, metadata);
  Bytes record;
  wire::AppendRecord(record, Opcode::kMetadata, content);
  MetadataIndex index{offset_, record.size(), metadata.name};
  if (Status s = WriteRaw(record); !s.ok()) return s;
  metadata_indexes_.push_back(index);
  ++stats_.metadata_count;
  return Status::Ok();
}

Status Writer::WriteAttachment(const Attachment& a) {
  if (!IsOpen()) return Status(StatusCode::kInvalidArgument, "WriteAttachment on a closed writer");
  if (Status s = CloseChunk(); !s.ok()) return s;
  Bytes content;
  wire::PutU64(content, a.log_time);
  wire::PutU64(content, a.create_time);
  wire::PutString(content, a.name);
  wire::PutString(content, a.media_type);
  wire::PutU64(content, a.data.size());
  wire::PutBytes(content, a.data.data(), a.data.size());
  wire::PutU32(content, options_.crcs ? Crc32(content.data(), content.size()) : 0);
  Bytes record;
  wire::AppendRecord(record, Opcode::kAttachment, content);
  AttachmentIndex index{offset_,       record.size(), a.log_time,  a.create_time,
                        a.data.size(), a.name,        a.media_type};
  if (Status s = WriteRaw(record); !s.ok()) return s;
  attachment_indexes_.push_back(std::move(index));
  ++stats_.attachment_count;
  return Status::Ok();
}

Status Writer::Flush() {
  if (!IsOpen()) return Status(StatusCode::kInvalidArgument, "Flush on a closed writer");
  if (Status s = CloseChunk(); !s.ok()) return s;
  return output_->Flush(options_.sync_on_flush);
}

Status Writer::Close() {
  if (!IsOpen()) return Status(StatusCode::kInvalidArgument, "Close on a closed writer");
  Status status = CloseChunk();
  auto write = [&](const Bytes& b) {
    if (status.ok()) status = WriteRaw(b);
  };
  Bytes rec;
  Bytes content;
  wire::PutU32(content, options_.crcs ? data_crc_.Value() : 0);
  wire::AppendRecord(rec, Opcode::kDataEnd, content);
  write(rec);

  std::uint64_t summary_start = 0;
  std::uint64_t summary_offset_start = 0;
  in_summary_ = true;  // the summary CRC covers everything from here to the footer's offsets
  if (options_.summary && status.ok()) {
    summary_start = offset_;
    struct Group {
      Opcode op;
      std::uint64_t start;
      std::uint64_t length;
    };
    std::vector<Group> groups;
    auto write_group = [&](Opcode op, std::size_t count, auto&& serialize) {
      if (count == 0 || !status.ok()) return;
      const std::uint64_t start = offset_;
      for (std::size_t i = 0; i < count; ++i) {
        content.clear();
        serialize(content, i);
        rec.clear();
        wire::AppendRecord(rec, op, content);
        write(rec);
      }
      groups.push_back({op, start, offset_ - start});
    };
    write_group(Opcode::kSchema, schemas_.size(),
                [&](Bytes& b, std::size_t i) { wire::SerializeSchema(b, schemas_[i]); });
    write_group(Opcode::kChannel, channels_.size(),
                [&](Bytes& b, std::size_t i) { wire::SerializeChannel(b, channels_[i]); });
    write_group(Opcode::kChunkIndex, chunk_indexes_.size(),
                [&](Bytes& b, std::size_t i) { wire::SerializeChunkIndex(b, chunk_indexes_[i]); });
    write_group(Opcode::kAttachmentIndex, attachment_indexes_.size(),
                [&](Bytes& b, std::size_t i) { wire::SerializeAttachmentIndex(b, attachment_indexes_[i]); });
    write_group(Opcode::kMetadataIndex, metadata_indexes_.size(),
                [&](Bytes& b, std::size_t i) { wire::SerializeMetadataIndex(b, metadata_indexes_[i]); });
    write_group(Opcode::kStatistics, 1, [&](Bytes& b, std::size_t) { wire::SerializeStatistics(b, stats_); });
    summary_offset_start = offset_;
    for (const Group& g : groups) {
      content.clear();
      wire::PutU8(content, static_cast<std::uint8_t>(g.op));
      wire::PutU64(content, g.start);
      wire::PutU64(content, g.length);
      rec.clear();
      wire::AppendRecord(rec, Opcode::kSummaryOffset, content);
      write(rec);
    }
  }
  rec.clear();
  wire::PutU8(rec, static_cast<std::uint8_t>(Opcode::kFooter));
  wire::PutU64(rec, 20);
  wire::PutU64(rec, summary_start);
  wire::PutU64(rec, summary_offset_start);
  write(rec);
  // The footer's own CRC field is excluded from what it covers.
  rec.clear();
  wire::PutU32(rec, (options_.crcs && summary_start != 0) ? summary_crc_.Value() : 0);
  rec.insert(rec.end(), kMagic.begin(), kMagic.end());
  write(rec);
  if (status.ok()) status = output_->Flush(options_.sync_on_flush);
  const Status close_status = output_->Close();
  if (status.ok()) status = close_status;
  closed_output_ = std::move(output_);
  output_.reset();
  return status;
}

std::uint64_t Writer::BytesWritten() const { return offset_ + chunk_.size(); }

std::unique_ptr<IWritable> Writer::ReleaseOutput() { return std::move(closed_output_); }

}  // namespace rover::mcap
