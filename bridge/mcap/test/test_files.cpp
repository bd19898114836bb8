#include "test_files.hpp"

#include <random>
#include <stdexcept>
#include <utility>

namespace rover::mcap::test {

std::shared_ptr<IReadable> Buf(std::vector<std::byte> bytes) {
  return std::make_shared<BufferReadable>(std::move(bytes));
}

TestFile MakeTestFile(const TestFileSpec& spec, bool close) {
  TestFile out;
  std::mt19937 rng(spec.seed);
  auto buffer = std::make_unique<BufferWritable>();
  BufferWritable* raw = buffer.get();
  Writer writer;
  WriterOptions options;
  options.compression = spec.compression;
  options.chunk_size_bytes = spec.chunk_size_bytes;
  options.chunked = spec.chunked;
  if (!writer.Open(std::move(buffer), options).ok()) throw std::runtime_error("open");
  std::vector<std::uint16_t> ids;
  for (int k = 0; k < spec.channels; ++k) {
    Schema s;
    s.name = "pkg::msg::Type_" + std::to_string(k);
    s.encoding = "omgidl";
    s.data = "module pkg { module msg { struct Type_" + std::to_string(k) + " { int64 stamp_ns; }; }; };";
    auto schema_id = writer.AddSchema(s);
    Channel c;
    c.schema_id = schema_id.value();
    c.topic = "/topic_" + std::to_string(k);
    c.message_encoding = "cdr";
    c.metadata = {{"qos", "reliable"}, {"index", std::to_string(k)}};
    ids.push_back(writer.AddChannel(c).value());
  }
  Timestamp t = 1'700'000'000'000'000'000ULL;
  std::uniform_int_distribution<int> pick(0, spec.channels - 1);
  std::uniform_int_distribution<int> size(0, 200);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<Timestamp> gap(1, 2'000'000);
  for (int i = 0; i < spec.messages; ++i) {
    ExpectedMessage m;
    m.channel_id = ids[static_cast<std::size_t>(pick(rng))];
    m.sequence = static_cast<std::uint32_t>(i);
    t += gap(rng);
    m.log_time = t;
    m.publish_time = t - 1000;
    m.data.resize(static_cast<std::size_t>(size(rng)));
    for (std::byte& b : m.data) b = static_cast<std::byte>(byte(rng));
    Message msg{m.channel_id, m.sequence, m.log_time, m.publish_time, m.data.data(), m.data.size()};
    if (!writer.Write(msg).ok()) throw std::runtime_error("write");
    out.messages.push_back(std::move(m));
    if (spec.flush_every > 0 && (i + 1) % spec.flush_every == 0) {
      if (!writer.Flush().ok()) throw std::runtime_error("flush");
      out.flush_points.emplace_back(static_cast<std::size_t>(raw->Size()), out.messages.size());
    }
  }
  if (close) {
    if (!writer.Close().ok()) throw std::runtime_error("close");
    out.bytes = raw->bytes();
  } else {
    // The process "dies": whatever reached the output is all there is.
    out.bytes = raw->bytes();
  }
  return out;
}

std::vector<ExpectedMessage> ReadAll(Reader& reader, Status* status, const ReadMessagesOptions& options) {
  std::vector<ExpectedMessage> got;
  const Status s = reader.ReadMessages(options, [&](const MessageView& v) {
    got.push_back({v.message.channel_id, v.message.sequence, v.message.log_time, v.message.publish_time,
                   std::vector<std::byte>(v.message.data, v.message.data + v.message.data_size)});
    return true;
  });
  if (status != nullptr) *status = s;
  return got;
}

}  // namespace rover::mcap::test
