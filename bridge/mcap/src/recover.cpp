#include "rover/mcap/recover.hpp"

#include "rover/mcap/reader.hpp"

namespace rover::mcap {
namespace {

// Lends the caller's sink to the Writer (which owns its output) without giving it away.
class BorrowedWritable final : public IWritable {
 public:
  explicit BorrowedWritable(IWritable& target) : target_(target) {}
  Status Write(const std::byte* data, std::size_t size) override { return target_.Write(data, size); }
  Status Flush(bool sync) override { return target_.Flush(sync); }
  Status Close() override { return Status::Ok(); }
  std::uint64_t Size() const override { return target_.Size(); }

 private:
  IWritable& target_;
};

}  // namespace

Result<RecoverReport> Recover(std::shared_ptr<IReadable> input, IWritable& output,
                              const RecoverOptions& options) {
  RecoverReport report;
  Reader reader;
  ReaderOptions reader_options;
  reader_options.force_scan = true;  // the summary, if any, is rebuilt from the data itself
  reader_options.max_record_bytes = options.max_record_bytes;
  if (Status s = reader.Open(std::move(input), reader_options); !s.ok()) return s;
  report.input_size_bytes = reader.file_size();
  report.input_was_complete = reader.complete();
  report.bytes_lost = reader.file_size() - reader.valid_data_end();
  report.notes = reader.warnings();

  WriterOptions writer_options = options.writer;
  writer_options.profile = reader.header().profile;
  if (options.keep_input_compression && !reader.chunk_indexes().empty()) {
    writer_options.compression =
        CompressionFromName(reader.chunk_indexes().front().compression).value_or(Compression::kNone);
  }
  Writer writer;
  if (Status s = writer.Open(std::make_unique<BorrowedWritable>(output), writer_options); !s.ok()) return s;
  // Ids are kept, so channel metadata and tools that refer to ids stay valid.
  for (const auto& [id, schema] : reader.schemas()) {
    auto r = writer.AddSchema(schema);
    if (!r.ok()) return r.status();
  }
  for (const auto& [id, channel] : reader.channels()) {
    Channel c = channel;
    if (c.schema_id != 0 && reader.schemas().count(c.schema_id) == 0) {
      report.notes.push_back("channel '" + c.topic + "' lost its schema; kept schema-less");
      c.schema_id = 0;
    }
    auto r = writer.AddChannel(c);
    if (!r.ok()) return r.status();
  }
  report.schemas = reader.schemas().size();
  report.channels = reader.channels().size();
  for (const Metadata& m : reader.metadata()) {
    if (Status s = writer.WriteMetadata(m); !s.ok()) return s;
    ++report.metadata_recovered;
  }
  for (const AttachmentIndex& ai : reader.attachment_indexes()) {
    auto a = reader.ReadAttachment(ai);
    if (!a.ok()) {
      report.notes.push_back("attachment '" + ai.name + "' dropped: " + a.status().ToString());
      continue;
    }
    if (Status s = writer.WriteAttachment(a.value()); !s.ok()) return s;
    ++report.attachments_recovered;
  }

  ReadMessagesOptions read_options;
  read_options.skip_corrupt_chunks = true;
  ReadMessagesStats stats;
  Status write_status;
  const Status read_status = reader.ReadMessages(
      read_options,
      [&](const MessageView& view) {
        write_status = writer.Write(view.message);
        if (!write_status.ok()) return false;
        if (report.messages_recovered == 0) report.first_log_time = view.message.log_time;
        report.last_log_time = view.message.log_time;
        ++report.messages_recovered;
        return true;
      },
      &stats);
  if (!write_status.ok()) return write_status;
  if (!read_status.ok()) return read_status;
  for (const std::string& e : stats.errors) report.notes.push_back("skipped: " + e);
  report.chunks_corrupt = stats.chunks_skipped;
  report.chunks_recovered = reader.chunk_indexes().size();
  report.chunks_recovered -= std::min(report.chunks_recovered, report.chunks_corrupt);
  if (Status s = writer.Close(); !s.ok()) return s;
  return report;
}

Result<RecoverReport> Recover(const std::string& input_path, const std::string& output_path,
                              const RecoverOptions& options) {
  if (input_path == output_path) {
    return Status(StatusCode::kInvalidArgument,
                  "recover must write a new file, not '" + input_path + "' itself");
  }
  auto input = FileReadable::Open(input_path);
  if (!input.ok()) return input.status();
  auto output = FileWritable::Create(output_path);
  if (!output.ok()) return output.status();
  auto report = Recover(std::shared_ptr<IReadable>(std::move(input).value()), *output.value(), options);
  if (!report.ok()) return report;
  if (Status s = output.value()->Close(); !s.ok()) return s;
  return report;
}

std::string FormatRecoverReport(const RecoverReport& r) {
  std::string out = "recovered " + std::to_string(r.messages_recovered) + " messages in " +
                    std::to_string(r.chunks_recovered) + " chunks (" + std::to_string(r.channels) +
                    " channels, " + std::to_string(r.schemas) + " schemas)";
  if (r.chunks_corrupt > 0) out += "; skipped " + std::to_string(r.chunks_corrupt) + " corrupt chunks";
  out += "; lost " + std::to_string(r.bytes_lost) + " bytes of torn tail out of " +
         std::to_string(r.input_size_bytes);
  if (r.messages_recovered > 0) {
    out +=
        "; log time " + std::to_string(r.first_log_time) + " .. " + std::to_string(r.last_log_time) + " ns";
  }
  if (r.input_was_complete) out += " (the input was already complete)";
  out += "\n";
  for (const std::string& n : r.notes) out += "  note: " + n + "\n";
  return out;
}

}  // namespace rover::mcap
