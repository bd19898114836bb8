// The fuzz entry point run over a bounded number of seeded mutations of valid files, so
// every build (g++ included) gets a fuzz pass without libFuzzer.
#include <sys/resource.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "test_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace rover::mcap {
namespace {

std::vector<std::uint8_t> Seed(Compression c, bool close) {
  test::TestFileSpec spec;
  spec.compression = c;
  spec.channels = 3;
  spec.messages = 60;
  spec.chunk_size_bytes = 512;
  spec.flush_every = close ? 0 : 20;
  const auto f = test::MakeTestFile(spec, close);
  const auto* p = reinterpret_cast<const std::uint8_t*>(f.bytes.data());
  return {p, p + f.bytes.size()};
}

// Every 16th file of tests/interop/mcap_features (another writer, every optional
// feature of the spec), when its Node tools are installed; none otherwise.
std::vector<std::vector<std::uint8_t>> FeatureFileSeeds() {
  namespace fs = std::filesystem;
  const fs::path tool_dir = ROVER_MCAP_FEATURES_DIR;
  std::vector<std::vector<std::uint8_t>> out;
  if (!fs::exists(tool_dir / "node_modules" / "@mcap" / "core")) return out;
  const fs::path dir = fs::path(::testing::TempDir()) / ("mcap_fuzz_seeds_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string command =
      "node '" + (tool_dir / "generate.mjs").string() + "' '" + dir.string() + "' >/dev/null 2>&1";
  if (std::system(command.c_str()) != 0) return out;
  for (int i = 0; fs::exists(dir / ("f" +
                                    std::string(i < 10    ? "00"
                                                : i < 100 ? "0"
                                                          : "") +
                                    std::to_string(i) + ".mcap"));
       i += 16) {
    std::ifstream in(dir / ("f" +
                            std::string(i < 10    ? "00"
                                        : i < 100 ? "0"
                                                  : "") +
                            std::to_string(i) + ".mcap"),
                     std::ios::binary);
    out.emplace_back((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  fs::remove_all(dir);
  return out;
}

TEST(McapFuzzSmoke, TwentyThousandSeededMutationsNeverCrash) {
  // A CPU-bound batch job that ctest runs beside the multi-process tests: at the lowest
  // priority it takes only the CPU time their real-time loops leave idle, so that it
  // never makes a vehicle miss its stop deadline (instrumented, it keeps a core busy
  // for minutes). Lowering one's own priority needs no privilege; if it fails anyway,
  // the test still runs, only less politely.
  (void)setpriority(PRIO_PROCESS, 0, 19);
  std::vector<std::vector<std::uint8_t>> seeds = {
      Seed(Compression::kNone, true), Seed(Compression::kZstd, true), Seed(Compression::kLz4, true),
      Seed(Compression::kZstd, false)};
  for (auto& s : FeatureFileSeeds()) seeds.push_back(std::move(s));
  RecordProperty("seeds", static_cast<int>(seeds.size()));
  std::mt19937 rng(20240607);
  auto uniform = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  constexpr int kIterations = 20000;
  for (int i = 0; i < kIterations; ++i) {
    std::vector<std::uint8_t> b = seeds[static_cast<std::size_t>(i) % seeds.size()];
    const int mutations = 1 + static_cast<int>(uniform(4));
    for (int m = 0; m < mutations && !b.empty(); ++m) {
      switch (uniform(6)) {
        case 0:  // bit flip
          b[uniform(b.size())] ^= static_cast<std::uint8_t>(1u << uniform(8));
          break;
        case 1:  // random byte
          b[uniform(b.size())] = static_cast<std::uint8_t>(uniform(256));
          break;
        case 2:  // truncate
          b.resize(uniform(b.size()));
          break;
        case 3: {  // a huge or off-by-some 64-bit length somewhere
          if (b.size() < 8) break;
          const std::size_t at = uniform(b.size() - 7);
          const std::uint64_t v = uniform(2) == 0 ? ~std::uint64_t{0} >> uniform(64) : uniform(1 << 16);
          for (int k = 0; k < 8; ++k)
            b[at + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(v >> (8 * k));
          break;
        }
        case 4: {  // duplicate a block
          const std::size_t from = uniform(b.size());
          const std::size_t len = std::min<std::size_t>(uniform(64) + 1, b.size() - from);
          const std::vector<std::uint8_t> piece(b.begin() + static_cast<std::ptrdiff_t>(from),
                                                b.begin() + static_cast<std::ptrdiff_t>(from + len));
          b.insert(b.begin() + static_cast<std::ptrdiff_t>(uniform(b.size())), piece.begin(), piece.end());
          break;
        }
        default: {  // erase a block
          const std::size_t from = uniform(b.size());
          const std::size_t len = std::min<std::size_t>(uniform(64) + 1, b.size() - from);
          b.erase(b.begin() + static_cast<std::ptrdiff_t>(from),
                  b.begin() + static_cast<std::ptrdiff_t>(from + len));
          break;
        }
      }
    }
    ASSERT_EQ(LLVMFuzzerTestOneInput(b.data(), b.size()), 0);
  }
}

}  // namespace
}  // namespace rover::mcap
