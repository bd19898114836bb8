#include "wire.hpp"

namespace rover::mcap::wire {

void PutStringMap(Bytes& b, const KeyValueMap& m) {
  Bytes body;
  for (const auto& [k, v] : m) {
    PutString(body, k);
    PutString(body, v);
  }
  PutU32(b, static_cast<std::uint32_t>(body.size()));
  PutBytes(b, body.data(), body.size());
}

void PutU16U64Map(Bytes& b, const std::map<std::uint16_t, std::uint64_t>& m) {
  PutU32(b, static_cast<std::uint32_t>(m.size() * 10));
  for (const auto& [k, v] : m) {
    PutU16(b, k);
    PutU64(b, v);
  }
}

void AppendRecord(Bytes& out, Opcode op, const Bytes& content) {
  PutU8(out, static_cast<std::uint8_t>(op));
  PutU64(out, content.size());
  PutBytes(out, content.data(), content.size());
}

void SerializeHeader(Bytes& b, const Header& h) {
  PutString(b, h.profile);
  PutString(b, h.library);
}

void SerializeSchema(Bytes& b, const Schema& s) {
  PutU16(b, s.id);
  PutString(b, s.name);
  PutString(b, s.encoding);
  PutString(b, s.data);  // uint32 length-prefixed bytes: same layout as a string
}

void SerializeChannel(Bytes& b, const Channel& c) {
  PutU16(b, c.id);
  PutU16(b, c.schema_id);
  PutString(b, c.topic);
  PutString(b, c.message_encoding);
  PutStringMap(b, c.metadata);
}

void SerializeChunkIndex(Bytes& b, const ChunkIndex& c) {
  PutU64(b, c.message_start_time);
  PutU64(b, c.message_end_time);
  PutU64(b, c.chunk_start_offset);
  PutU64(b, c.chunk_length);
  PutU16U64Map(b, c.message_index_offsets);
  PutU64(b, c.message_index_length);
  PutString(b, c.compression);
  PutU64(b, c.compressed_size);
  PutU64(b, c.uncompressed_size);
}

void SerializeStatistics(Bytes& b, const Statistics& s) {
  PutU64(b, s.message_count);
  PutU16(b, s.schema_count);
  PutU32(b, s.channel_count);
  PutU32(b, s.attachment_count);
  PutU32(b, s.metadata_count);
  PutU32(b, s.chunk_count);
  PutU64(b, s.message_start_time);
  PutU64(b, s.message_end_time);
  PutU16U64Map(b, s.channel_message_counts);
}

void SerializeMetadata(Bytes& b, const Metadata& m) {
  PutString(b, m.name);
  PutStringMap(b, m.metadata);
}

void SerializeMetadataIndex(Bytes& b, const MetadataIndex& m) {
  PutU64(b, m.offset);
  PutU64(b, m.length);
  PutString(b, m.name);
}

void SerializeAttachmentIndex(Bytes& b, const AttachmentIndex& a) {
  PutU64(b, a.offset);
  PutU64(b, a.length);
  PutU64(b, a.log_time);
  PutU64(b, a.create_time);
  PutU64(b, a.data_size);
  PutString(b, a.name);
  PutString(b, a.media_type);
}

bool Cursor::StringMap(KeyValueMap& m) {
  Cursor sub(nullptr, 0);
  if (!Sub32(sub)) return false;
  m.clear();
  while (sub.remaining() > 0) {
    std::string k;
    std::string v;
    if (!sub.String(k) || !sub.String(v)) return false;
    m[std::move(k)] = std::move(v);
  }
  return true;
}

bool Cursor::U16U64Map(std::map<std::uint16_t, std::uint64_t>& m) {
  Cursor sub(nullptr, 0);
  if (!Sub32(sub)) return false;
  m.clear();
  while (sub.remaining() > 0) {
    std::uint16_t k = 0;
    std::uint64_t v = 0;
    if (!sub.U16(k) || !sub.U64(v)) return false;
    m[k] = v;
  }
  return true;
}

bool ParseHeader(Cursor c, Header& h) { return c.String(h.profile) && c.String(h.library); }

bool ParseSchema(Cursor c, Schema& s) {
  return c.U16(s.id) && c.String(s.name) && c.String(s.encoding) && c.String(s.data);
}

bool ParseChannel(Cursor c, Channel& ch) {
  return c.U16(ch.id) && c.U16(ch.schema_id) && c.String(ch.topic) && c.String(ch.message_encoding) &&
         c.StringMap(ch.metadata);
}

bool ParseChunkIndex(Cursor c, ChunkIndex& ci) {
  return c.U64(ci.message_start_time) && c.U64(ci.message_end_time) && c.U64(ci.chunk_start_offset) &&
         c.U64(ci.chunk_length) && c.U16U64Map(ci.message_index_offsets) && c.U64(ci.message_index_length) &&
         c.String(ci.compression) && c.U64(ci.compressed_size) && c.U64(ci.uncompressed_size);
}

bool ParseStatistics(Cursor c, Statistics& s) {
  return c.U64(s.message_count) && c.U16(s.schema_count) && c.U32(s.channel_count) &&
         c.U32(s.attachment_count) && c.U32(s.metadata_count) && c.U32(s.chunk_count) &&
         c.U64(s.message_start_time) && c.U64(s.message_end_time) && c.U16U64Map(s.channel_message_counts);
}

bool ParseMetadata(Cursor c, Metadata& m) { return c.String(m.name) && c.StringMap(m.metadata); }

bool ParseMetadataIndex(Cursor c, MetadataIndex& m) {
  return c.U64(m.offset) && c.U64(m.length) && c.String(m.name);
}

bool ParseAttachmentIndex(Cursor c, AttachmentIndex& a) {
  return c.U64(a.offset) && c.U64(a.length) && c.U64(a.log_time) && c.U64(a.create_time) &&
         c.U64(a.data_size) && c.String(a.name) && c.String(a.media_type);
}

}  // namespace rover::mcap::wire
