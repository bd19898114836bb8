#pragma once
// Where MCAP bytes go and come from. The writer and reader only see these
// interfaces, so tests use memory buffers and the recorder uses files.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "rover/mcap/status.hpp"

namespace rover::mcap {

/// A sink for the writer: appends bytes in order.
class IWritable {
 public:
  virtual ~IWritable() = default;
  [[nodiscard]] virtual Status Write(const std::byte* data, std::size_t size) = 0;
  /// Hands everything written so far to the OS (and, if sync, to the disk), so a killed
  /// process does not lose it.
  [[nodiscard]] virtual Status Flush(bool sync) = 0;
  /// Ends the sink (closes a file). Further writes fail.
  [[nodiscard]] virtual Status Close() = 0;
  /// [bytes] written so far.
  [[nodiscard]] virtual std::uint64_t Size() const = 0;
};

/// Random-access source for the reader.
class IReadable {
 public:
  virtual ~IReadable() = default;
  /// [bytes] total size.
  [[nodiscard]] virtual std::uint64_t Size() const = 0;
  /// Reads exactly size bytes at offset into out (resized). Precondition checked, not
  /// assumed: offset + size beyond Size() is a kTruncated status, not a crash.
  [[nodiscard]] virtual Status Read(std::uint64_t offset, std::uint64_t size,
                                    std::vector<std::byte>& out) = 0;
  /// All Size() bytes when they sit in memory (BufferReadable), else nullptr;
  /// the reader then parses in place instead of copying each record out.
  [[nodiscard]] virtual const std::byte* Data() const { return nullptr; }
};

/// A file written with buffered stdio; Flush() is fflush (+ fsync when asked).
class FileWritable final : public IWritable {
 public:
  [[nodiscard]] static Result<std::unique_ptr<FileWritable>> Create(const std::string& path);
  ~FileWritable() override;
  FileWritable(const FileWritable&) = delete;
  FileWritable& operator=(const FileWritable&) = delete;

  Status Write(const std::byte* data, std::size_t size) override;
  Status Flush(bool sync) override;
  Status Close() override;
  std::uint64_t Size() const override { return size_; }

 private:
  FileWritable(std::FILE* file, std::string path);
  std::FILE* file_;
  std::string path_;
  std::uint64_t size_ = 0;
};

/// A file that appears under its name only once complete: written as "<path>.partial"
/// in the same directory; Close() fsyncs it and renames it over <path> (atomic on one
/// file system). Destroyed before a successful Close(), it removes the partial file, so
/// a failed or abandoned write leaves nothing behind (a killed process leaves only the
/// ".partial", never a half-written <path>).
class AtomicFileWritable final : public IWritable {
 public:
  [[nodiscard]] static Result<std::unique_ptr<AtomicFileWritable>> Create(const std::string& path);
  ~AtomicFileWritable() override;
  AtomicFileWritable(const AtomicFileWritable&) = delete;
  AtomicFileWritable& operator=(const AtomicFileWritable&) = delete;

  Status Write(const std::byte* data, std::size_t size) override { return file_->Write(data, size); }
  Status Flush(bool sync) override { return file_->Flush(sync); }
  Status Close() override;
  std::uint64_t Size() const override { return file_->Size(); }

 private:
  AtomicFileWritable(std::unique_ptr<FileWritable> file, std::string path);

  std::unique_ptr<FileWritable> file_;
  std::string path_;
  bool committed_ = false;
};

/// Bytes kept in memory (tests, fuzzing, benchmarks).
class BufferWritable final : public IWritable {
 public:
  Status Write(const std::byte* data, std::size_t size) override;
  Status Flush(bool /*sync*/) override { return Status::Ok(); }
  Status Close() override { return Status::Ok(); }
  std::uint64_t Size() const override { return bytes_.size(); }
  [[nodiscard]] const std::vector<std::byte>& bytes() const { return bytes_; }
  [[nodiscard]] std::vector<std::byte>& bytes() { return bytes_; }

 private:
  std::vector<std::byte> bytes_;
};

/// A file read with pread(2), a whole record (a 1 MiB chunk) per call into the caller's
/// reused buffer. Not mmap(2): on the virtual machines measured (docs/BENCHMARKS.md) the
/// first touch of every mapped page cost more than copying it out of the page cache.
class FileReadable final : public IReadable {
 public:
  [[nodiscard]] static Result<std::unique_ptr<FileReadable>> Open(const std::string& path);
  ~FileReadable() override;
  FileReadable(const FileReadable&) = delete;
  FileReadable& operator=(const FileReadable&) = delete;

  std::uint64_t Size() const override { return size_; }
  Status Read(std::uint64_t offset, std::uint64_t size, std::vector<std::byte>& out) override;

 private:
  FileReadable(int fd, std::uint64_t size, std::string path);
  int fd_;
  std::uint64_t size_;
  std::string path_;
};

/// A memory buffer (copied in, or moved in).
class BufferReadable final : public IReadable {
 public:
  explicit BufferReadable(std::vector<std::byte> bytes) : bytes_(std::move(bytes)) {}
  BufferReadable(const void* data, std::size_t size);
  std::uint64_t Size() const override { return bytes_.size(); }
  Status Read(std::uint64_t offset, std::uint64_t size, std::vector<std::byte>& out) override;
  const std::byte* Data() const override { return bytes_.empty() ? nullptr : bytes_.data(); }

 private:
  std::vector<std::byte> bytes_;
};

}  // namespace rover::mcap
