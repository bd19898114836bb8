#include "rover/dashboard/snapshot.hpp"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cstdio>
#include <ctime>

namespace rover::dashboard {
namespace {

std::vector<uint8_t> Encode(const char* ext, const cv::Mat& image, const std::vector<int>& params) {
  std::vector<uint8_t> bytes;
  if (image.empty()) return bytes;
  try {
    if (!cv::imencode(ext, image, bytes, params)) bytes.clear();
  } catch (const cv::Exception&) {
    // Unsupported depth or channel count: report as an empty result, not a throw.
    bytes.clear();
  }
  return bytes;
}

}  // namespace

std::vector<uint8_t> EncodePng(const cv::Mat& image, int compression) {
  return Encode(".png", image, {cv::IMWRITE_PNG_COMPRESSION, std::clamp(compression, 0, 9)});
}

std::vector<uint8_t> EncodeJpeg(const cv::Mat& image, int quality) {
  return Encode(".jpg", image, {cv::IMWRITE_JPEG_QUALITY, std::clamp(quality, 0, 100)});
}

std::string FormatUtcBasic(int64_t unix_ns) {
  char buf[40];
  const std::size_t n = FormatUtcBasic(unix_ns, buf, sizeof buf);
  return std::string(buf, n);
}

std::size_t FormatUtcBasic(int64_t unix_ns, char* out, std::size_t size) {
  if (size == 0) return 0;
  // Floor division so times before 1970 still print a valid millisecond field.
  int64_t seconds = unix_ns / 1'000'000'000;
  int64_t rem_ns = unix_ns % 1'000'000'000;
  if (rem_ns < 0) {
    rem_ns += 1'000'000'000;
    --seconds;
  }
  const auto t = static_cast<std::time_t>(seconds);
  std::tm tm{};
  int n = 0;
  if (gmtime_r(&t, &tm) == nullptr) {
    n = std::snprintf(out, size, "%s", "00000000T000000.000Z");
  } else {
    n = std::snprintf(out, size, "%04d%02d%02dT%02d%02d%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1,
                      tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(rem_ns / 1'000'000));
  }
  return n <= 0 ? 0 : std::min(static_cast<std::size_t>(n), size - 1);
}

SnapshotNamer::SnapshotNamer(std::string folder, std::string prefix)
    : folder_(std::move(folder)), prefix_(std::move(prefix)) {
  while (folder_.size() > 1 && folder_.back() == '/') folder_.pop_back();
}

std::string SnapshotNamer::Next(int64_t unix_ns, const std::string& ext, const std::string& tag) {
  std::string stem = prefix_ + "-" + FormatUtcBasic(unix_ns);
  if (!tag.empty()) stem += "-" + tag;
  if (stem == last_stem_) {
    ++repeat_;
  } else {
    last_stem_ = stem;
    repeat_ = 0;
  }
  std::string name = stem;
  if (repeat_ > 0) name += "-" + std::to_string(repeat_);
  name += "." + (ext.empty() ? std::string("png") : ext);
  if (folder_.empty()) return name;
  return folder_ == "/" ? "/" + name : folder_ + "/" + name;
}

}  // namespace rover::dashboard
