#include "compression.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <cstring>

namespace rover::mcap {

const char* CompressionName(Compression compression) {
  switch (compression) {
    case Compression::kNone: return "";
    case Compression::kZstd: return "zstd";
    case Compression::kLz4: return "lz4";
  }
  return "";
}

std::optional<Compression> CompressionFromName(std::string_view name) {
  if (name.empty() || name == "none") return Compression::kNone;
  if (name == "zstd") return Compression::kZstd;
  if (name == "lz4") return Compression::kLz4;
  return std::nullopt;
}

Compressor::Compressor(Compression compression, int level) : compression_(compression), level_(level) {
  if (compression_ == Compression::kZstd) zstd_cctx_ = ZSTD_createCCtx();
}

Compressor::~Compressor() { ZSTD_freeCCtx(static_cast<ZSTD_CCtx*>(zstd_cctx_)); }

Status Compressor::Compress(const std::uint8_t* src, std::size_t size, std::vector<std::uint8_t>& dst) {
  switch (compression_) {
    case Compression::kNone: dst.assign(src, src + size); return Status::Ok();
    case Compression::kZstd: {
      if (zstd_cctx_ == nullptr) return Status(StatusCode::kIoError, "zstd context allocation failed");
      dst.resize(ZSTD_compressBound(size));
      const std::size_t n = ZSTD_compressCCtx(static_cast<ZSTD_CCtx*>(zstd_cctx_), dst.data(), dst.size(),
                                              src, size, level_ == 0 ? 1 : level_);
      if (ZSTD_isError(n) != 0u)
        return Status(StatusCode::kIoError, std::string("zstd: ") + ZSTD_getErrorName(n));
      dst.resize(n);
      return Status::Ok();
    }
    case Compression::kLz4: {
      LZ4F_preferences_t prefs{};
      prefs.frameInfo.contentSize = size;  // lets readers check the size before inflating
      prefs.compressionLevel = level_;
      dst.resize(LZ4F_compressFrameBound(size, &prefs));
      const std::size_t n = LZ4F_compressFrame(dst.data(), dst.size(), src, size, &prefs);
      if (LZ4F_isError(n) != 0u)
        return Status(StatusCode::kIoError, std::string("lz4: ") + LZ4F_getErrorName(n));
      dst.resize(n);
      return Status::Ok();
    }
  }
  return Status(StatusCode::kUnsupported, "unknown compression");
}

Decompressor::Decompressor() = default;

Decompressor::~Decompressor() {
  ZSTD_freeDCtx(static_cast<ZSTD_DCtx*>(zstd_dctx_));
  if (lz4_dctx_ != nullptr) LZ4F_freeDecompressionContext(static_cast<LZ4F_dctx*>(lz4_dctx_));
}

Status Decompressor::Decompress(const std::string& compression, const std::uint8_t* src, std::size_t size,
                                std::uint64_t uncompressed_size, std::uint8_t* dst) {
  if (compression.empty()) {
    if (size != uncompressed_size) {
      return Status(StatusCode::kMalformed, "uncompressed chunk has " + std::to_string(size) +
                                                " bytes of records but declares " +
                                                std::to_string(uncompressed_size));
    }
    if (size > 0) std::memcpy(dst, src, size);
    return Status::Ok();
  }
  if (compression == "zstd") {
    const unsigned long long declared = ZSTD_getFrameContentSize(src, size);
    if (declared == ZSTD_CONTENTSIZE_ERROR) return Status(StatusCode::kDecompressError, "not a zstd frame");
    if (declared != ZSTD_CONTENTSIZE_UNKNOWN && declared != uncompressed_size) {
      return Status(StatusCode::kDecompressError, "zstd frame holds " + std::to_string(declared) +
                                                      " bytes, chunk declares " +
                                                      std::to_string(uncompressed_size));
    }
    if (zstd_dctx_ == nullptr) zstd_dctx_ = ZSTD_createDCtx();
    if (zstd_dctx_ == nullptr) return Status(StatusCode::kDecompressError, "zstd context allocation failed");
    const std::size_t n = ZSTD_decompressDCtx(static_cast<ZSTD_DCtx*>(zstd_dctx_), dst,
                                              static_cast<std::size_t>(uncompressed_size), src, size);
    if (ZSTD_isError(n) != 0u)
      return Status(StatusCode::kDecompressError, std::string("zstd: ") + ZSTD_getErrorName(n));
    if (n != uncompressed_size) {
      return Status(StatusCode::kDecompressError, "zstd produced " + std::to_string(n) +
                                                      " bytes, chunk declares " +
                                                      std::to_string(uncompressed_size));
    }
    return Status::Ok();
  }
  if (compression == "lz4") {
    if (lz4_dctx_ == nullptr) {
      LZ4F_dctx* dctx = nullptr;
      if (LZ4F_isError(LZ4F_createDecompressionContext(&dctx, LZ4F_VERSION)) != 0u) {
        return Status(StatusCode::kDecompressError, "lz4 context allocation failed");
      }
      lz4_dctx_ = dctx;
    }
    auto* dctx = static_cast<LZ4F_dctx*>(lz4_dctx_);
    LZ4F_resetDecompressionContext(dctx);  // a failed frame leaves it mid-frame
    const auto out_size = static_cast<std::size_t>(uncompressed_size);
    // The output stays put until the frame is done: linked blocks need no copy of the
    // history into the context (what stableDst = 0 costs, a second pass over the data).
    LZ4F_decompressOptions_t options{};
    options.stableDst = 1;
    std::size_t in_pos = 0;
    std::size_t out_pos = 0;
    while (true) {
      std::size_t out_n = out_size - out_pos;
      std::size_t in_n = size - in_pos;
      const std::size_t hint = LZ4F_decompress(dctx, dst + out_pos, &out_n, src + in_pos, &in_n, &options);
      if (LZ4F_isError(hint) != 0u) {
        return Status(StatusCode::kDecompressError, std::string("lz4: ") + LZ4F_getErrorName(hint));
      }
      in_pos += in_n;
      out_pos += out_n;
      if (hint == 0) break;  // frame complete
      if (in_n == 0 && out_n == 0) {
        return Status(StatusCode::kDecompressError, in_pos >= size
                                                        ? "lz4 frame is truncated"
                                                        : "lz4 frame holds more than the declared size");
      }
    }
    if (out_pos != uncompressed_size) {
      return Status(StatusCode::kDecompressError, "lz4 produced " + std::to_string(out_pos) +
                                                      " bytes, chunk declares " +
                                                      std::to_string(uncompressed_size));
    }
    return Status::Ok();
  }
  return Status(StatusCode::kUnsupported, "unknown chunk compression '" + compression + "'");
}

}  // namespace rover::mcap
