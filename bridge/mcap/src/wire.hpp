#pragma once
// Little-endian MCAP serialization helpers (internal). Appenders grow a byte vector;
// Cursor reads with a bounds check on every field and never reads past its span.
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "rover/mcap/records.hpp"

namespace rover::mcap::wire {

using Bytes = std::vector<std::uint8_t>;

inline void PutU8(Bytes& b, std::uint8_t v) { b.push_back(v); }
inline void PutU16(Bytes& b, std::uint16_t v) {
  b.push_back(static_cast<std::uint8_t>(v));
  b.push_back(static_cast<std::uint8_t>(v >> 8));
}
inline void PutU32(Bytes& b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
inline void PutU64(Bytes& b, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
inline void StoreU64(std::uint8_t* p, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline void StoreU32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline void StoreU16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
// Loads are single unaligned moves (memcpy) on a little-endian host, the byte order
// MCAP uses; the reader's hot loop is mostly these.
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the MCAP loads below assume a little-endian host");
inline std::uint64_t LoadU64(const std::uint8_t* p) {
  std::uint64_t v;
  std::memcpy(&v, p, sizeof(v));
  return v;
}
inline std::uint32_t LoadU32(const std::uint8_t* p) {
  std::uint32_t v;
  std::memcpy(&v, p, sizeof(v));
  return v;
}
inline std::uint16_t LoadU16(const std::uint8_t* p) {
  std::uint16_t v;
  std::memcpy(&v, p, sizeof(v));
  return v;
}
inline void PutBytes(Bytes& b, const void* data, std::size_t size) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  b.insert(b.end(), p, p + size);
}
inline void PutString(Bytes& b, const std::string& s) {
  PutU32(b, static_cast<std::uint32_t>(s.size()));
  PutBytes(b, s.data(), s.size());
}
void PutStringMap(Bytes& b, const KeyValueMap& m);
void PutU16U64Map(Bytes& b, const std::map<std::uint16_t, std::uint64_t>& m);

/// Opcode + uint64 length + content.
void AppendRecord(Bytes& out, Opcode op, const Bytes& content);

// Record content serializers (content only, without opcode and length).
void SerializeHeader(Bytes& b, const Header& h);
void SerializeSchema(Bytes& b, const Schema& s);
void SerializeChannel(Bytes& b, const Channel& c);
void SerializeChunkIndex(Bytes& b, const ChunkIndex& c);
void SerializeStatistics(Bytes& b, const Statistics& s);
void SerializeMetadata(Bytes& b, const Metadata& m);
void SerializeMetadataIndex(Bytes& b, const MetadataIndex& m);
void SerializeAttachmentIndex(Bytes& b, const AttachmentIndex& a);

/// Bounds-checked reader over [data, data + size). Every getter returns false (and
/// leaves the cursor failed) instead of reading past the end.
class Cursor {
 public:
  Cursor(const std::uint8_t* data, std::uint64_t size) : data_(data), size_(size) {}
  [[nodiscard]] std::uint64_t remaining() const { return size_ - pos_; }
  [[nodiscard]] std::uint64_t pos() const { return pos_; }
  [[nodiscard]] const std::uint8_t* here() const { return data_ + pos_; }

  bool U8(std::uint8_t& v) {
    if (remaining() < 1) return false;
    v = data_[pos_++];
    return true;
  }
  bool U16(std::uint16_t& v) {
    if (remaining() < 2) return false;
    v = LoadU16(data_ + pos_);
    pos_ += 2;
    return true;
  }
  bool U32(std::uint32_t& v) {
    if (remaining() < 4) return false;
    v = LoadU32(data_ + pos_);
    pos_ += 4;
    return true;
  }
  bool U64(std::uint64_t& v) {
    if (remaining() < 8) return false;
    v = LoadU64(data_ + pos_);
    pos_ += 8;
    return true;
  }
  bool Skip(std::uint64_t n) {
    if (remaining() < n) return false;
    pos_ += n;
    return true;
  }
  bool String(std::string& s) {
    std::uint32_t n = 0;
    if (!U32(n) || remaining() < n) return false;
    s.assign(reinterpret_cast<const char*>(data_ + pos_), n);
    pos_ += n;
    return true;
  }
  /// A uint32 byte-length prefix; returns a sub-cursor over exactly those bytes.
  bool Sub32(Cursor& sub) {
    std::uint32_t n = 0;
    if (!U32(n) || remaining() < n) return false;
    sub = Cursor(data_ + pos_, n);
    pos_ += n;
    return true;
  }
  bool StringMap(KeyValueMap& m);
  bool U16U64Map(std::map<std::uint16_t, std::uint64_t>& m);

 private:
  const std::uint8_t* data_;
  std::uint64_t size_;
  std::uint64_t pos_ = 0;
};

// Record content parsers: false when the content is too short or inconsistent.
// Extra trailing bytes are allowed (the spec lets records grow new fields).
bool ParseHeader(Cursor c, Header& h);
bool ParseSchema(Cursor c, Schema& s);
bool ParseChannel(Cursor c, Channel& ch);
bool ParseChunkIndex(Cursor c, ChunkIndex& ci);
bool ParseStatistics(Cursor c, Statistics& s);
bool ParseMetadata(Cursor c, Metadata& m);
bool ParseMetadataIndex(Cursor c, MetadataIndex& m);
bool ParseAttachmentIndex(Cursor c, AttachmentIndex& a);

/// Fixed prefix of a Message record's content: channel(2) + sequence(4) + two times(16).
inline constexpr std::uint64_t kMessagePrefixBytes = 22;
/// opcode(1) + length(8).
inline constexpr std::uint64_t kRecordPrefixBytes = 9;
/// Footer record (9 + 20) followed by the magic.
inline constexpr std::uint64_t kFooterRecordBytes = 29;

}  // namespace rover::mcap::wire
