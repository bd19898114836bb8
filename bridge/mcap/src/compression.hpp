#pragma once
// zstd / lz4 (frame format) chunk compression (internal).
#include <cstdint>
#include <string>
#include <vector>

#include "rover/mcap/records.hpp"
#include "rover/mcap/status.hpp"

namespace rover::mcap {

/// Reusable compression contexts for one writer.
class Compressor {
 public:
  Compressor(Compression compression, int level);
  ~Compressor();
  Compressor(const Compressor&) = delete;
  Compressor& operator=(const Compressor&) = delete;
  /// Compresses src into dst (resized to the compressed size).
  [[nodiscard]] Status Compress(const std::uint8_t* src, std::size_t size, std::vector<std::uint8_t>& dst);

 private:
  Compression compression_;
  int level_;
  void* zstd_cctx_ = nullptr;
};

/// Decompresses a chunk's records, which must come out exactly uncompressed_size bytes.
/// The caller has already bounded uncompressed_size (it is allocated up front).
[[nodiscard]] Status Decompress(const std::string& compression, const std::uint8_t* src,
                                std::size_t size, std::uint64_t uncompressed_size,
                                std::vector<std::uint8_t>& dst);

}  // namespace rover::mcap
