// Loading a block's records: a chunk's header, decompression and CRC check, or a run of
// loose records in place.
#include "rover/mcap/reader.hpp"

#include "compression.hpp"
#include "reader_internal.hpp"
#include "rover/mcap/crc32.hpp"
#include "wire.hpp"

namespace rover::mcap {

using wire::Cursor;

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

}  // namespace rover::mcap
