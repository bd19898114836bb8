// The CRC checks: Verify() over the whole file, and ReadAttachment()'s own.
#include "rover/mcap/reader.hpp"

#include <algorithm>

#include "reader_internal.hpp"
#include "rover/mcap/crc32.hpp"
#include "wire.hpp"

namespace rover::mcap {

using wire::Cursor;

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
