// Opening a file (magic, header, footer; then the summary or a scan) and the record
// access the rest of the Reader builds on.
#include "rover/mcap/reader.hpp"

#include <algorithm>

#include "compression.hpp"
#include "reader_internal.hpp"
#include "wire.hpp"

namespace rover::mcap {

using wire::Cursor;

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

}  // namespace rover::mcap
