#pragma once
// Seeded test recordings built with the writer, kept in memory.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rover/mcap/reader.hpp"
#include "rover/mcap/writer.hpp"

namespace rover::mcap::test {

struct ExpectedMessage {
  std::uint16_t channel_id;
  std::uint32_t sequence;
  Timestamp log_time;
  Timestamp publish_time;
  std::vector<std::byte> data;
  bool operator==(const ExpectedMessage& o) const {
    return channel_id == o.channel_id && sequence == o.sequence && log_time == o.log_time &&
           publish_time == o.publish_time && data == o.data;
  }
};

struct TestFileSpec {
  Compression compression = Compression::kZstd;
  int channels = 7;
  int messages = 3000;
  std::uint64_t chunk_size_bytes = 16 * 1024;
  bool chunked = true;
  std::uint32_t seed = 42;
  /// Call Flush() after this many messages (0 = never); models the recorder's 1 s tick.
  int flush_every = 0;
};

struct TestFile {
  std::vector<std::byte> bytes;
  std::vector<ExpectedMessage> messages;  ///< in write order (log times increase)
  /// bytes.size() at each Flush(): [(file size, messages written before it)].
  std::vector<std::pair<std::size_t, std::size_t>> flush_points;
};

/// A recording with `channels` topics "/topic_k" (schemas "pkg::msg::Type_k", omgidl),
/// random payload sizes 0..200 bytes, strictly increasing log times with random gaps.
/// close = false leaves it as a killed recorder would (no Data End, summary or footer).
TestFile MakeTestFile(const TestFileSpec& spec, bool close = true);

/// A reader's input over these bytes, in memory.
std::shared_ptr<IReadable> Buf(std::vector<std::byte> bytes);

/// Every message of an open reader, in delivery order; status into *status.
std::vector<ExpectedMessage> ReadAll(Reader& reader, Status* status, const ReadMessagesOptions& options = {});

}  // namespace rover::mcap::test
