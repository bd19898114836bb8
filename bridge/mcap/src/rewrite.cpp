#include "rover/mcap/rewrite.hpp"

#include <algorithm>
#include <map>
#include <memory>
#include <set>
#include <tuple>

#include "rover/common/format.hpp"
#include "rover/mcap/io.hpp"
#include "rover/mcap/reader.hpp"

namespace rover::mcap {
namespace {

struct Input {
  std::string path;
  Reader reader;
  std::map<std::uint16_t, std::uint16_t> channel_out;  // kept input channel id -> output id
  std::set<std::string> topics;                        // the kept channels' topics
  std::set<std::string> latched_topics;                // the kept latched channels' topics
};

// The latched channels' messages already written, by (publish time, bytes): the same
// sample again (a split file's or a cut's copy at its start, stamped with a later log
// time and its own sequence) is written once. Latched channels are few and slow.
class LatchedRepeats {
 public:
  void AddChannel(std::uint16_t channel_out) { written_[channel_out]; }
  // True when `message` (on its output channel) is latched and was written before;
  // otherwise remembers it.
  bool IsRepeat(const Message& message) {
    const auto channel = written_.find(message.channel_id);
    if (channel == written_.end()) return false;
    return !channel->second
                .emplace(message.publish_time,
                         std::vector<std::byte>(message.data, message.data + message.data_size))
                .second;
  }

 private:
  std::map<std::uint16_t, std::set<std::pair<Timestamp, std::vector<std::byte>>>> written_;
};

// Writes one message to the output unless it repeats a latched sample.
Status WriteOnce(Writer& writer, LatchedRepeats& repeats, const Message& message, RewriteReport* report) {
  if (repeats.IsRepeat(message)) {
    ++report->latched_repeats_dropped;
    return Status::Ok();
  }
  if (Status s = writer.Write(message); !s.ok()) return s;
  ++report->messages_written;
  return Status::Ok();
}

// Messages copied out of the readers (a MessageView's bytes live only during its
// callback), with their output channel id. One byte arena
// for all of them, so holding a window allocates per growth, not per message.
class HeldMessages {
 public:
  void Add(const Message& message, std::uint16_t channel_out) {
    Held held{message, bytes_.size()};
    held.message.channel_id = channel_out;
    bytes_.insert(bytes_.end(), message.data, message.data + message.data_size);
    held_.push_back(held);
  }
  // By log time; ties keep the order of arrival (input order, then file order).
  void SortByLogTime() {
    std::stable_sort(held_.begin(), held_.end(),
                     [](const Held& a, const Held& b) { return a.message.log_time < b.message.log_time; });
  }
  Status WriteAll(Writer& writer, LatchedRepeats& repeats, RewriteReport* report) {
    for (Held& held : held_) {
      held.message.data = bytes_.data() + held.offset;
      if (Status s = WriteOnce(writer, repeats, held.message, report); !s.ok()) return s;
    }
    return Status::Ok();
  }
  void Clear() {
    held_.clear();
    bytes_.clear();
  }

 private:
  struct Held {
    Message message;
    std::size_t offset;  // of its bytes in bytes_
  };
  std::vector<std::byte> bytes_;
  std::vector<Held> held_;
};

Status OpenInputs(const std::vector<std::string>& paths, const std::string& output_path,
                  std::vector<std::unique_ptr<Input>>* inputs, RewriteReport* report) {
  if (paths.empty()) return Status(StatusCode::kInvalidArgument, "no input file");
  for (const std::string& path : paths) {
    if (path == output_path) {
      return Status(StatusCode::kInvalidArgument, "the output must differ from every input (" + path + ")");
    }
    auto input = std::make_unique<Input>();
    input->path = path;
    if (Status s = input->reader.Open(path); !s.ok()) return Annotate(s, "cannot read " + path);
    for (const std::string& w : input->reader.warnings())
      report->notes.push_back(fmt::format("{}: {}", path, w));
    if (!inputs->empty() && input->reader.header().profile != inputs->front()->reader.header().profile) {
      return Status(StatusCode::kInvalidArgument,
                    fmt::format("{} has profile '{}' and {} '{}': one output holds one profile", path,
                                input->reader.header().profile, inputs->front()->path,
                                inputs->front()->reader.header().profile));
    }
    inputs->push_back(std::move(input));
  }
  report->inputs = paths.size();
  return Status::Ok();
}

// Registers the kept channels (and their schemas) of every input in the output, one
// output channel per distinct (topic, schema, encoding, metadata).
Status AddChannels(Writer& writer, const RewriteOptions& options, std::vector<std::unique_ptr<Input>>& inputs,
                   LatchedRepeats& repeats, RewriteReport* report) {
  std::map<std::tuple<std::string, std::uint16_t, std::string, KeyValueMap>, std::uint16_t> channels;
  std::set<std::uint16_t> schemas;
  for (auto& input : inputs) {
    for (const auto& [id, channel] : input->reader.channels()) {
      if (options.keep && !options.keep(channel)) continue;
      Channel out = channel;
      out.id = 0;
      out.schema_id = 0;
      if (channel.schema_id != 0) {
        const auto schema = input->reader.schemas().find(channel.schema_id);
        if (schema == input->reader.schemas().end()) {
          report->notes.push_back(input->path + ": channel '" + channel.topic +
                                  "' lost its schema; kept schema-less");
        } else {
          Schema s = schema->second;
          s.id = 0;  // the writer gives identical schemas one id
          ROVER_ASSIGN_OR_RETURN(out.schema_id, writer.AddSchema(s));
          schemas.insert(out.schema_id);
        }
      }
      auto key = std::make_tuple(out.topic, out.schema_id, out.message_encoding, out.metadata);
      auto found = channels.find(key);
      if (found == channels.end()) {
        ROVER_ASSIGN_OR_RETURN(const std::uint16_t out_id, writer.AddChannel(out));
        found = channels.emplace(std::move(key), out_id).first;
      }
      input->channel_out[id] = found->second;
      input->topics.insert(channel.topic);
      if (options.latched && options.latched(channel)) {
        input->latched_topics.insert(channel.topic);
        repeats.AddChannel(found->second);
      }
    }
  }
  report->channels = channels.size();
  report->schemas = schemas.size();
  return Status::Ok();
}

Status CopyMetadata(Writer& writer, const std::vector<std::unique_ptr<Input>>& inputs,
                    RewriteReport* report) {
  std::set<std::pair<std::string, KeyValueMap>> written;
  for (const auto& input : inputs) {
    for (const Metadata& metadata : input->reader.metadata()) {
      if (!written.emplace(metadata.name, metadata.metadata).second) continue;
      if (Status s = writer.WriteMetadata(metadata); !s.ok()) return s;
      ++report->metadata;
    }
  }
  return Status::Ok();
}

// ReadMessages of one input, its kept channels only, mapped to their output ids.
Status ReadKept(Input& input, const RewriteOptions& options, const std::set<std::string>& topics,
                Timestamp start, Timestamp end,
                const std::function<void(const Message&, std::uint16_t)>& on_message, RewriteReport* report) {
  ReadMessagesOptions read;
  read.topics = topics;
  read.start_time = start;
  read.end_time = end;
  read.skip_corrupt_chunks = options.skip_corrupt_chunks;
  ReadMessagesStats stats;
  const Status status = input.reader.ReadMessages(
      read,
      [&](const MessageView& view) {
        const auto out = input.channel_out.find(view.channel.id);
        if (out != input.channel_out.end()) on_message(view.message, out->second);
        return true;
      },
      &stats);
  report->chunks_skipped += stats.chunks_skipped;
  for (const std::string& e : stats.errors) report->notes.push_back(input.path + ": skipped a chunk: " + e);
  return status.ok() ? status : Annotate(status, input.path);
}

// The newest message of each latched channel from before start_time, written again at
// start_time (in their own log-time order). Latched topics are few and slow, so each
// is copied on its own.
Status WriteLatched(Writer& writer, const RewriteOptions& options,
                    std::vector<std::unique_ptr<Input>>& inputs, LatchedRepeats& repeats,
                    RewriteReport* report) {
  if (options.start_time == 0) return Status::Ok();
  struct Newest {
    Message message;
    std::vector<std::byte> bytes;
  };
  std::map<std::uint16_t, Newest> newest;  // by output channel
  for (auto& input : inputs) {
    if (input->latched_topics.empty()) continue;
    const Status status = ReadKept(
        *input, options, input->latched_topics, 0, options.start_time - 1,
        [&](const Message& message, std::uint16_t channel_out) {
          auto [it, inserted] = newest.try_emplace(channel_out);
          if (!inserted && it->second.message.log_time > message.log_time) return;
          it->second.message = message;
          it->second.message.channel_id = channel_out;
          it->second.bytes.assign(message.data, message.data + message.data_size);
        },
        report);
    if (!status.ok()) return status;
  }
  std::vector<Newest*> order;
  for (auto& entry : newest) order.push_back(&entry.second);
  std::stable_sort(order.begin(), order.end(), [](const Newest* a, const Newest* b) {
    return a->message.log_time < b->message.log_time;
  });
  for (Newest* n : order) {
    n->message.log_time = options.start_time;
    n->message.data = n->bytes.data();
    const std::uint64_t written = report->messages_written;
    if (Status s = WriteOnce(writer, repeats, n->message, report); !s.ok()) return s;
    report->latched_repeated += report->messages_written - written;
  }
  return Status::Ok();
}

// The log-time span of the inputs' messages within the options' range; false when
// there is none.
bool MessageSpan(const std::vector<std::unique_ptr<Input>>& inputs, const RewriteOptions& options,
                 Timestamp* first, Timestamp* last) {
  bool any = false;
  for (const auto& input : inputs) {
    const Statistics& stats = input->reader.statistics();
    if (stats.message_count == 0) continue;
    *first = any ? std::min(*first, stats.message_start_time) : stats.message_start_time;
    *last = any ? std::max(*last, stats.message_end_time) : stats.message_end_time;
    any = true;
  }
  if (!any) return false;
  *first = std::max(*first, options.start_time);
  *last = std::min(*last, options.end_time);
  return *first <= *last;
}

// One input: its messages stream straight from the reader to the writer. Several:
// merged one window of log time at a time.
Status CopyMessages(Writer& writer, const RewriteOptions& options,
                    std::vector<std::unique_ptr<Input>>& inputs, LatchedRepeats& repeats,
                    RewriteReport* report) {
  Status write_status = Status::Ok();
  if (inputs.size() == 1) {
    Input& input = *inputs.front();
    if (input.topics.empty()) return Status::Ok();
    const Status status = ReadKept(
        input, options, input.topics, options.start_time, options.end_time,
        [&](const Message& message, std::uint16_t channel_out) {
          if (!write_status.ok()) return;
          Message out = message;
          out.channel_id = channel_out;
          write_status = WriteOnce(writer, repeats, out, report);
        },
        report);
    return status.ok() ? write_status : status;
  }
  Timestamp first = 0;
  Timestamp last = 0;
  if (!MessageSpan(inputs, options, &first, &last)) return Status::Ok();
  const Timestamp window = std::max<Timestamp>(options.merge_window_ns, 1);
  HeldMessages held;
  for (Timestamp start = first;;) {
    const Timestamp end = last - start < window ? last : start + window - 1;
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      Input& input = *inputs[i];
      if (input.topics.empty()) continue;
      const Status status = ReadKept(
          input, options, input.topics, start, end,
          [&](const Message& message, std::uint16_t channel_out) { held.Add(message, channel_out); }, report);
      if (!status.ok()) return status;
    }
    held.SortByLogTime();
    if (Status s = held.WriteAll(writer, repeats, report); !s.ok()) return s;
    held.Clear();
    if (end == last) break;
    start = end + 1;
  }
  return Status::Ok();
}

}  // namespace

Result<RewriteReport> Rewrite(const std::vector<std::string>& input_paths, const std::string& output_path,
                              const RewriteOptions& options) {
  if (options.start_time > options.end_time) {
    return Status(StatusCode::kInvalidArgument, fmt::format("the range ends ({} ns) before it starts ({} ns)",
                                                            options.end_time, options.start_time));
  }
  RewriteReport report;
  std::vector<std::unique_ptr<Input>> inputs;
  if (Status s = OpenInputs(input_paths, output_path, &inputs, &report); !s.ok()) return s;
  RewriteOptions absolute = options;
  if (options.times_from_first_message) {
    Timestamp first = 0;
    Timestamp last = 0;
    RewriteOptions everything;
    if (MessageSpan(inputs, everything, &first, &last)) {
      const Timestamp max = ~Timestamp{0};
      absolute.start_time = max - first < options.start_time ? max : first + options.start_time;
      absolute.end_time = max - first < options.end_time ? max : first + options.end_time;
    }
  }
  ROVER_ASSIGN_OR_RETURN(auto output, AtomicFileWritable::Create(output_path));
  WriterOptions writer_options = absolute.writer;
  writer_options.profile = inputs.front()->reader.header().profile;
  Writer writer;
  if (Status s = writer.Open(std::move(output), writer_options); !s.ok()) return s;
  LatchedRepeats repeats;
  if (Status s = AddChannels(writer, absolute, inputs, repeats, &report); !s.ok()) return s;
  if (Status s = CopyMetadata(writer, inputs, &report); !s.ok()) return s;
  if (Status s = WriteLatched(writer, absolute, inputs, repeats, &report); !s.ok()) return s;
  if (Status s = CopyMessages(writer, absolute, inputs, repeats, &report); !s.ok()) return s;
  report.first_log_time = writer.statistics().message_start_time;
  report.last_log_time = writer.statistics().message_end_time;
  // Close() writes the summary and renames the finished file into place; until then
  // (and on any error above, when the writer and its output are destroyed) nothing is
  // at output_path.
  if (Status s = writer.Close(); !s.ok()) return s;
  return report;
}

std::string FormatRewriteReport(const RewriteReport& report, const std::string& output_path) {
  const double span_s = report.last_log_time > report.first_log_time
                            ? static_cast<double>(report.last_log_time - report.first_log_time) * 1e-9
                            : 0.0;
  std::string text = fmt::format(
      "wrote {} messages ({} latched repeated at the start) on {} channels, {} schemas, {} metadata records, "
      "{:.3f} s of log time, from {} input file{} into {}",
      report.messages_written, report.latched_repeated, report.channels, report.schemas, report.metadata,
      span_s, report.inputs, report.inputs == 1 ? "" : "s", output_path);
  if (report.latched_repeats_dropped > 0) {
    text += fmt::format("; {} repeated latched samples written once", report.latched_repeats_dropped);
  }
  if (report.chunks_skipped > 0) text += fmt::format("; skipped {} corrupt chunks", report.chunks_skipped);
  for (const std::string& note : report.notes) text += "\n  note: " + note;
  return text;
}

}  // namespace rover::mcap
