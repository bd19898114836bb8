#pragma once
// Value-or-error results for MCAP I/O. Expected failures (missing files, truncated or
// corrupt recordings) are values, never exceptions: the reader is fed untrusted bytes.
#include <optional>
#include <string>
#include <utility>

namespace rover::mcap {

enum class StatusCode {
  kOk,
  kIoError,          ///< the operating system refused a read or write
  kInvalidArgument,  ///< the caller broke an API precondition (unknown channel, closed writer)
  kBadMagic,         ///< not an MCAP file (or a different major version)
  kTruncated,        ///< the file ends inside a record
  kMalformed,        ///< a record's fields do not fit its declared length, or lengths are absurd
  kCrcMismatch,      ///< a stored CRC32 does not match the bytes it covers
  kDecompressError,  ///< zstd / lz4 failed, or the result has the wrong size
  kUnsupported,      ///< e.g. an unknown chunk compression
};

/// The name of a code ("crc mismatch"), for messages.
[[nodiscard]] const char* StatusCodeName(StatusCode code);

class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}
  static Status Ok() { return {}; }

  [[nodiscard]] bool ok() const { return code_ == StatusCode::kOk; }
  [[nodiscard]] StatusCode code() const { return code_; }
  [[nodiscard]] const std::string& message() const { return message_; }
  /// "crc mismatch: chunk at offset 123: ..." or "ok".
  [[nodiscard]] std::string ToString() const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

/// A value or the Status that explains why there is none.
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : value_(std::move(value)) {}  // NOLINT(google-explicit-constructor)
  Result(Status status) : status_(std::move(status)) {  // NOLINT(google-explicit-constructor)
    if (status_.ok()) status_ = Status(StatusCode::kInvalidArgument, "Result built from an ok Status");
  }

  [[nodiscard]] bool ok() const { return value_.has_value(); }
  [[nodiscard]] const Status& status() const { return status_; }
  /// Precondition: ok().
  [[nodiscard]] T& value() & { return *value_; }
  [[nodiscard]] const T& value() const& { return *value_; }
  [[nodiscard]] T&& value() && { return std::move(*value_); }
  T* operator->() { return &*value_; }
  const T* operator->() const { return &*value_; }

 private:
  std::optional<T> value_;
  Status status_;
};

}  // namespace rover::mcap
