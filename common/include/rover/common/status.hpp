#pragma once
// The one error convention of roverlink (docs/ERRORS.md):
//  * expected failures (a missing or malformed file, a bad option value, an
//    unreachable device) are values: a Status, or a Result<T> holding a value or the
//    Status that explains why there is none. The message names the culprit (file,
//    line, key, value) and reads as one sentence after "error: ".
//  * broken preconditions (a programming error) are ROVER_CHECK failures: they abort
//    with the file, line and condition, in every build type.
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <optional>
#include <string>
#include <utility>

namespace rover {

enum class StatusCode {
  kOk,
  kInvalidArgument,   ///< a value out of range or of the wrong kind (a caller's or user's)
  kNotFound,          ///< a named file, key, course or enclave does not exist
  kIoError,           ///< the operating system refused a read or write
  kParseError,        ///< text that does not follow its format (TOML, terrain, mission)
  kUnavailable,       ///< a resource that exists but cannot be used now (device, port)
  kPermissionDenied,  ///< credentials missing, invalid or not allowing the action
  kBadMagic,          ///< a binary file of another format (or another major version)
  kTruncated,         ///< a binary file ends inside a record
  kMalformed,         ///< a record's fields do not fit its declared length, or absurd lengths
  kCrcMismatch,       ///< a stored checksum does not match the bytes it covers
  kDecompressError,   ///< zstd / lz4 failed, or the result has the wrong size
  kUnsupported,       ///< a feature this build does not implement (e.g. a compression)
  kInternal,          ///< a failure of a dependency that should not happen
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
  Result(T value) : value_(std::move(value)) {}         // NOLINT(google-explicit-constructor)
  Result(Status status) : status_(std::move(status)) {  // NOLINT(google-explicit-constructor)
    if (status_.ok()) status_ = Status(StatusCode::kInternal, "Result built from an ok Status");
  }

  [[nodiscard]] bool ok() const { return value_.has_value(); }
  [[nodiscard]] const Status& status() const { return status_; }
  /// Precondition: ok().
  [[nodiscard]] T& value() & { return *value_; }
  [[nodiscard]] const T& value() const& { return *value_; }
  [[nodiscard]] T&& value() && { return std::move(*value_); }
  T* operator->() { return &*value_; }
  const T* operator->() const { return &*value_; }
  T& operator*() & { return *value_; }
  const T& operator*() const& { return *value_; }

 private:
  std::optional<T> value_;
  Status status_;
};

/// The same code with "prefix: " before the message (e.g. the file a key came from);
/// an ok Status stays ok.
[[nodiscard]] inline Status Annotate(const Status& status, const std::string& prefix) {
  if (status.ok()) return status;
  return Status(status.code(), prefix + ": " + status.message());
}

/// The first non-ok Status of a list (all are evaluated): for a loader's chain of
/// reads into a scratch copy, where only the first error is reported.
[[nodiscard]] inline Status FirstError(std::initializer_list<Status> statuses) {
  for (const Status& s : statuses) {
    if (!s.ok()) return s;
  }
  return Status::Ok();
}

namespace detail {
// Cold and out of line: a check on a hot path (the model's pod accessors) costs one
// predicted branch, not the inlined report.
[[noreturn, gnu::cold, gnu::noinline]] inline void CheckFailed(const char* file, int line,
                                                               const char* condition, const char* message) {
  std::fprintf(stderr, "%s:%d: precondition failed: %s%s%s\n", file, line, condition,
               message[0] != '\0' ? ": " : "", message);
  std::abort();
}
}  // namespace detail

}  // namespace rover

/// A precondition of the calling code (a programming error if false): aborts with the
/// location, the condition and the message, in every build type. Not for user input:
/// that gets a Status.
#define ROVER_CHECK(condition, message)                                      \
  do {                                                                       \
    if (__builtin_expect(!(condition), 0)) {                                 \
      ::rover::detail::CheckFailed(__FILE__, __LINE__, #condition, message); \
    }                                                                        \
  } while (false)

/// Returns the Status of `expr` from the calling function when it is not ok.
#define ROVER_RETURN_IF_ERROR(expr)                \
  do {                                             \
    ::rover::Status rover_status_ = (expr);        \
    if (!rover_status_.ok()) return rover_status_; \
  } while (false)

#define ROVER_STATUS_CONCAT_INNER_(a, b) a##b
#define ROVER_STATUS_CONCAT_(a, b) ROVER_STATUS_CONCAT_INNER_(a, b)

/// `lhs = value of the Result expression`, or returns its Status from the calling
/// function when it holds none: ROVER_ASSIGN_OR_RETURN(writer_, Writer<T>::Create(p, spec));
/// `lhs` may declare a variable (`auto x`). One statement; not inside an unbraced if.
#define ROVER_ASSIGN_OR_RETURN(lhs, ...) \
  ROVER_ASSIGN_OR_RETURN_IMPL_(ROVER_STATUS_CONCAT_(rover_result_, __LINE__), lhs, __VA_ARGS__)
#define ROVER_ASSIGN_OR_RETURN_IMPL_(result, lhs, ...) \
  auto result = (__VA_ARGS__);                         \
  if (!result.ok()) return result.status();            \
  lhs = std::move(result).value()
