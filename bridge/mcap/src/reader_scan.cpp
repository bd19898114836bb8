// The linear scan of the data section: what a missing or incomplete summary lacks
// (schemas, channels, chunk indexes, blocks, counts, unindexed attachments and metadata).
#include "rover/mcap/reader.hpp"

#include <algorithm>
#include <map>
#include <set>

#include "reader_internal.hpp"
#include "wire.hpp"

namespace rover::mcap {

using wire::Cursor;

namespace {

// [bytes] a run of records outside chunks is cut into blocks of about this size, so a
// reader of a file that is not in memory holds a bounded piece of it.
constexpr std::uint64_t kLooseBlockBytes = 4u << 20;

}  // namespace

// One pass over the data section, record by record, from after the header to the
// footer, a torn tail or the end of the file.
class Reader::Scanner {
 public:
  explicit Scanner(Reader& reader) : r_(reader), pos_(reader.valid_data_end_) {  // after the header
    // Attachments and metadata the summary indexed are already known: the scan adds the rest.
    for (const AttachmentIndex& ai : r_.attachment_indexes_) known_attachments_.insert(ai.offset);
    for (const MetadataIndex& mi : r_.metadata_indexes_) known_metadata_.insert(mi.offset);
  }

  void Run() {
    while (Next()) {
    }
    CloseLoose();
    Finish();
  }

 private:
  bool Next();
  void DataRecord(const RecordView& rec, std::uint64_t record_length);
  void LooseMessage(const RecordView& rec, std::uint64_t record_length);
  void ChunkRecord(const RecordView& rec, std::uint64_t record_length);
  Block ChunkContents(const Block& block, const std::uint8_t* records, std::uint64_t size);
  void AttachmentRecord(Cursor c, std::uint64_t record_length);
  void MetadataRecord(const Cursor& body, std::uint64_t record_length);
  void Finish();

  void NoteTime(Timestamp t) {
    Statistics& st = r_.statistics_;
    if (st.message_count == 0 || t < st.message_start_time) st.message_start_time = t;
    if (st.message_count == 0 || t > st.message_end_time) st.message_end_time = t;
    ++st.message_count;
  }
  void CloseLoose() {
    if (loose_open_) r_.blocks_.push_back(loose_);
    loose_open_ = false;
  }

  Reader& r_;
  std::uint64_t pos_;
  bool in_summary_ = false;
  std::map<std::uint16_t, std::uint64_t> counts_;  // messages per channel id
  std::set<std::uint64_t> known_attachments_;
  std::set<std::uint64_t> known_metadata_;
  // The open run of loose records (outside chunks) that holds messages.
  Block loose_{0, 0, 0, 0, false, -1};
  bool loose_open_ = false;
  BlockBuffer buffer_;
  std::vector<std::byte> scratch_;
};

Status Reader::Scan() {
  scanned_ = true;
  Scanner(*this).Run();
  return Status::Ok();
}

// Scans the record at pos_; false once the scan is over.
bool Reader::Scanner::Next() {
  if (pos_ == r_.file_size_) {
    if (!r_.complete_)
      r_.warnings_.push_back("the file ends after " + std::to_string(pos_) + " bytes without a footer");
    return false;
  }
  RecordView rec;
  if (Status s = r_.RecordAt(pos_, scratch_, rec); !s.ok()) {
    r_.warnings_.push_back("torn tail: " + s.ToString() + "; " + std::to_string(r_.file_size_ - pos_) +
                           " bytes after the last intact record are ignored");
    return false;
  }
  const std::uint8_t op = rec.opcode;
  const std::uint64_t record_length = wire::kRecordPrefixBytes + rec.length;
  if (in_summary_) {
    if (op == static_cast<std::uint8_t>(Opcode::kFooter)) {
      if (pos_ + record_length + kMagic.size() == r_.file_size_) r_.valid_data_end_ = r_.file_size_;
      return false;
    }
    pos_ += record_length;
    return true;
  }
  if (op != kMessageOp && op != kSchemaOp && op != kChannelOp) CloseLoose();
  DataRecord(rec, record_length);
  if (op == static_cast<std::uint8_t>(Opcode::kFooter)) return false;
  pos_ += record_length;
  if (!r_.used_summary_ && (!in_summary_ || op == static_cast<std::uint8_t>(Opcode::kDataEnd)))
    r_.valid_data_end_ = pos_;
  return true;
}

void Reader::Scanner::DataRecord(const RecordView& rec, std::uint64_t record_length) {
  const std::uint8_t op = rec.opcode;
  const Cursor body(rec.content, rec.length);
  switch (static_cast<Opcode>(op)) {
    case Opcode::kSchema:
    case Opcode::kChannel:
      (void)r_.AddSchemaOrChannel(op, rec.content, rec.length);
      if (loose_open_) loose_.length = pos_ + record_length - loose_.offset;
      break;
    case Opcode::kMessage: LooseMessage(rec, record_length); break;
    case Opcode::kChunk: ChunkRecord(rec, record_length); break;
    case Opcode::kAttachment: AttachmentRecord(body, record_length); break;
    case Opcode::kMetadata: MetadataRecord(body, record_length); break;
    case Opcode::kDataEnd: {
      Cursor c = body;
      r_.data_end_offset_ = pos_;
      if (!c.U32(r_.data_crc_)) r_.data_crc_ = 0;
      in_summary_ = true;
      break;
    }
    case Opcode::kFooter:
      // A footer without Data End: the data section simply ends here.
      if (pos_ + record_length + kMagic.size() == r_.file_size_) r_.valid_data_end_ = r_.file_size_;
      break;
    default: break;  // message indexes (rebuilt from chunks), unknown opcodes: skipped per spec
  }
}

void Reader::Scanner::LooseMessage(const RecordView& rec, std::uint64_t record_length) {
  if (rec.length < wire::kMessagePrefixBytes) {
    r_.warnings_.push_back("malformed message record" + At(pos_) + " skipped");
    return;
  }
  const Timestamp log_time = wire::LoadU64(rec.content + 6);
  if (loose_open_ && pos_ + record_length - loose_.offset > kLooseBlockBytes) CloseLoose();
  if (!loose_open_) {
    loose_ = Block{log_time, log_time, pos_, 0, false, -1};
    loose_open_ = true;
  }
  loose_.start_time = std::min(loose_.start_time, log_time);
  loose_.end_time = std::max(loose_.end_time, log_time);
  loose_.length = pos_ + record_length - loose_.offset;
  NoteTime(log_time);
  ++counts_[wire::LoadU16(rec.content)];
}

void Reader::Scanner::ChunkRecord(const RecordView& rec, std::uint64_t record_length) {
  ChunkIndex ci;
  std::uint64_t records_pos = 0;
  std::uint32_t crc = 0;
  if (Status s = r_.ParseChunkHeader(rec.content, rec.length, pos_, ci, records_pos, crc); !s.ok()) {
    r_.warnings_.push_back(s.ToString());
    return;
  }
  r_.chunk_indexes_.push_back(ci);
  const Block block{ci.message_start_time, ci.message_end_time, pos_, record_length, true, -1};
  ++r_.statistics_.chunk_count;
  const std::uint8_t* records = nullptr;
  std::uint64_t size = 0;
  if (Status s = r_.LoadBlock(block, buffer_, records, size); !s.ok()) {
    r_.warnings_.push_back(s.ToString());
    r_.blocks_.push_back(block);  // reading it reports (or, if asked, skips) the error
    return;
  }
  r_.blocks_.push_back(ChunkContents(block, records, size));
}

// The chunk's schemas, channels and message counts, and its own time range, from its
// messages: a writer may leave it 0.
Reader::Block Reader::Scanner::ChunkContents(const Block& block, const std::uint8_t* records,
                                             std::uint64_t size) {
  bool any = false;
  Block actual = block;
  Cursor r(records, size);
  while (r.remaining() > 0) {
    std::uint8_t rop = 0;
    std::uint64_t rlen = 0;
    if (!r.U8(rop) || !r.U64(rlen) || rlen > r.remaining()) {
      r_.warnings_.push_back("chunk" + At(pos_) + ": inner record overruns the chunk");
      break;
    }
    if (rop == kSchemaOp || rop == kChannelOp) {
      (void)r_.AddSchemaOrChannel(rop, r.here(), rlen);
    } else if (rop == kMessageOp && rlen >= wire::kMessagePrefixBytes) {
      const Timestamp t = wire::LoadU64(r.here() + 6);
      actual.start_time = any ? std::min(actual.start_time, t) : t;
      actual.end_time = any ? std::max(actual.end_time, t) : t;
      any = true;
      NoteTime(t);
      ++counts_[wire::LoadU16(r.here())];
    }
    r.Skip(rlen);
  }
  return actual;
}

void Reader::Scanner::AttachmentRecord(Cursor c, std::uint64_t record_length) {
  if (known_attachments_.count(pos_) > 0) return;
  AttachmentIndex ai;
  ai.offset = pos_;
  ai.length = record_length;
  if (!c.U64(ai.log_time) || !c.U64(ai.create_time) || !c.String(ai.name) || !c.String(ai.media_type) ||
      !c.U64(ai.data_size)) {
    r_.warnings_.push_back("malformed attachment" + At(pos_) + " skipped");
    return;
  }
  r_.attachment_indexes_.push_back(std::move(ai));
}

void Reader::Scanner::MetadataRecord(const Cursor& body, std::uint64_t record_length) {
  if (known_metadata_.count(pos_) > 0) return;
  Metadata m;
  if (!wire::ParseMetadata(body, m)) {
    r_.warnings_.push_back("malformed metadata" + At(pos_) + " skipped");
    return;
  }
  r_.metadata_indexes_.push_back({pos_, record_length, m.name});
  r_.metadata_.push_back(std::move(m));
}

// What the statistics count, from what the scan found.
void Reader::Scanner::Finish() {
  std::sort(r_.attachment_indexes_.begin(), r_.attachment_indexes_.end(),
            [](const AttachmentIndex& a, const AttachmentIndex& b) { return a.offset < b.offset; });
  Statistics& st = r_.statistics_;
  st.schema_count = static_cast<std::uint16_t>(std::min<std::size_t>(r_.schemas_.size(), 0xFFFF));
  st.channel_count = static_cast<std::uint32_t>(r_.channels_.size());
  st.attachment_count = static_cast<std::uint32_t>(r_.attachment_indexes_.size());
  st.metadata_count = static_cast<std::uint32_t>(r_.metadata_.size());
  st.channel_message_counts = std::move(counts_);
}

}  // namespace rover::mcap
