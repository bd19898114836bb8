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

/// Reusable decompression contexts for one reader (a context per chunk would cost an
/// allocation and a table setup each time).
class Decompressor {
 public:
  Decompressor();
  ~Decompressor();
  Decompressor(const Decompressor&) = delete;
  Decompressor& operator=(const Decompressor&) = delete;
  /// Decompresses a chunk's records into dst, which holds uncompressed_size bytes; they
  /// must come out exactly that size. The caller has already bounded uncompressed_size.
  [[nodiscard]] Status Decompress(const std::string& compression, const std::uint8_t* src, std::size_t size,
                                  std::uint64_t uncompressed_size, std::uint8_t* dst);

 private:
  void* zstd_dctx_ = nullptr;
  void* lz4_dctx_ = nullptr;
};

}  // namespace rover::mcap
