#pragma once
// Image encoding and snapshot file names. Pure: no file is written here (the
// app writes the bytes), so everything is testable without a file system.
#include <opencv2/core.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace rover::dashboard {

/// PNG bytes of a BGR (or grey) image; empty on failure (e.g. empty image).
/// compression 0..9 (OpenCV's IMWRITE_PNG_COMPRESSION; 1 is fast, 9 small).
[[nodiscard]] std::vector<uint8_t> EncodePng(const cv::Mat& image, int compression = 1);
/// JPEG bytes, quality 0..100 (clamped); empty on failure.
[[nodiscard]] std::vector<uint8_t> EncodeJpeg(const cv::Mat& image, int quality = 85);

/// UTC ISO-8601 basic format with milliseconds: "20261213T161500.123Z".
[[nodiscard]] std::string FormatUtcBasic(int64_t unix_ns);
/// The same into out[0..size) without allocating (NUL-terminated when size > 0);
/// returns the length written (20, or less when size is too small).
std::size_t FormatUtcBasic(int64_t unix_ns, char* out, std::size_t size);

/// Builds snapshot paths "<folder>/<prefix>-20261213T161500.123Z[-<tag>].<ext>".
/// Two names requested for the same millisecond get "-1", "-2"... so no
/// snapshot overwrites another.
class SnapshotNamer {
 public:
  explicit SnapshotNamer(std::string folder, std::string prefix = "dashboard");
  /// ext without the dot ("png", "jpg"); tag e.g. "exit", "sigusr1" (optional).
  [[nodiscard]] std::string Next(int64_t unix_ns, const std::string& ext = "png",
                                 const std::string& tag = "");
  [[nodiscard]] const std::string& folder() const { return folder_; }

 private:
  std::string folder_;
  std::string prefix_;
  std::string last_stem_;
  int repeat_ = 0;
};

}  // namespace rover::dashboard
