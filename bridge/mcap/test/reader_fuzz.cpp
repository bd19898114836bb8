// libFuzzer entry point for the reader: open, read every message, describe, verify and
// recover an arbitrary byte string. Built by clang with -fsanitize=fuzzer
// (ROVERLINK_FUZZ) and, with g++, into mcap_fuzz_smoke's bounded mutation pass. Seeds:
// the feature files of tests/interop/mcap_features, e.g.
//   node tests/interop/mcap_features/generate.mjs corpus && build/.../mcap_reader_fuzzer corpus
#include <cstddef>
#include <cstdint>
#include <memory>

#include "rover/mcap/info.hpp"
#include "rover/mcap/reader.hpp"
#include "rover/mcap/recover.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rover::mcap;  // NOLINT(google-build-using-namespace)
  auto input = std::make_shared<BufferReadable>(data, size);
  ReaderOptions options;
  options.max_record_bytes = 16u << 20;  // keeps the fuzzer's allocations small
  for (const bool scan : {false, true}) {
    options.force_scan = scan;
    Reader reader;
    if (!reader.Open(input, options).ok()) return 0;
    std::uint64_t bytes = 0;
    (void)reader.ReadMessages({}, [&](const MessageView& m) {
      bytes += m.message.data_size;
      return true;
    });
    (void)FormatInfo(Describe(reader));
    (void)reader.Verify();
  }
  RecoverOptions recover;
  recover.max_record_bytes = 16u << 20;
  BufferWritable output;
  (void)Recover(input, output, recover);
  return 0;
}
