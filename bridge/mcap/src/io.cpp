#include "rover/mcap/io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace rover::mcap {
namespace {

std::string Errno() { return std::strerror(errno); }

}  // namespace

Result<std::unique_ptr<FileWritable>> FileWritable::Create(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return Status(StatusCode::kIoError, "cannot create '" + path + "': " + Errno());
  return std::unique_ptr<FileWritable>(new FileWritable(f, path));
}

FileWritable::FileWritable(std::FILE* file, std::string path) : file_(file), path_(std::move(path)) {
  // A large stdio buffer: the writer hands over whole chunks, so fewer syscalls.
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
}

FileWritable::~FileWritable() {
  if (file_ != nullptr) std::fclose(file_);
}

Status FileWritable::Write(const std::byte* data, std::size_t size) {
  if (file_ == nullptr) return Status(StatusCode::kIoError, "write to closed file '" + path_ + "'");
  if (size > 0 && std::fwrite(data, 1, size, file_) != size) {
    return Status(StatusCode::kIoError, "write to '" + path_ + "' failed: " + Errno());
  }
  size_ += size;
  return Status::Ok();
}

Status FileWritable::Flush(bool sync) {
  if (file_ == nullptr) return Status(StatusCode::kIoError, "flush of closed file '" + path_ + "'");
  if (std::fflush(file_) != 0)
    return Status(StatusCode::kIoError, "flush of '" + path_ + "' failed: " + Errno());
  if (sync && ::fsync(::fileno(file_)) != 0) {
    return Status(StatusCode::kIoError, "fsync of '" + path_ + "' failed: " + Errno());
  }
  return Status::Ok();
}

Status FileWritable::Close() {
  if (file_ == nullptr) return Status::Ok();
  const int rc = std::fclose(file_);
  file_ = nullptr;
  if (rc != 0) return Status(StatusCode::kIoError, "close of '" + path_ + "' failed: " + Errno());
  return Status::Ok();
}

Result<std::unique_ptr<AtomicFileWritable>> AtomicFileWritable::Create(const std::string& path) {
  auto file = FileWritable::Create(path + ".partial");
  if (!file.ok()) return file.status();
  return std::unique_ptr<AtomicFileWritable>(new AtomicFileWritable(std::move(file).value(), path));
}

AtomicFileWritable::AtomicFileWritable(std::unique_ptr<FileWritable> file, std::string path)
    : file_(std::move(file)), path_(std::move(path)) {}

AtomicFileWritable::~AtomicFileWritable() {
  if (committed_) return;
  (void)file_->Close();
  std::remove((path_ + ".partial").c_str());
}

Status AtomicFileWritable::Close() {
  if (committed_) return Status::Ok();
  if (Status s = file_->Flush(/*sync=*/true); !s.ok()) return s;
  if (Status s = file_->Close(); !s.ok()) return s;
  const std::string partial = path_ + ".partial";
  if (std::rename(partial.c_str(), path_.c_str()) != 0) {
    return Status(StatusCode::kIoError, "cannot rename '" + partial + "' to '" + path_ + "': " + Errno());
  }
  committed_ = true;
  return Status::Ok();
}

Status BufferWritable::Write(const std::byte* data, std::size_t size) {
  bytes_.insert(bytes_.end(), data, data + size);
  return Status::Ok();
}

Result<std::unique_ptr<FileReadable>> FileReadable::Open(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return Status(StatusCode::kIoError, "cannot open '" + path + "': " + Errno());
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return Status(StatusCode::kIoError, "'" + path + "' is not a regular file");
  }
  return std::unique_ptr<FileReadable>(new FileReadable(fd, static_cast<std::uint64_t>(st.st_size), path));
}

FileReadable::FileReadable(int fd, std::uint64_t size, std::string path)
    : fd_(fd), size_(size), path_(std::move(path)) {}

FileReadable::~FileReadable() { ::close(fd_); }

Status FileReadable::Read(std::uint64_t offset, std::uint64_t size, std::vector<std::byte>& out) {
  if (offset > size_ || size > size_ - offset) {
    return Status(StatusCode::kTruncated, "read of " + std::to_string(size) + " bytes at offset " +
                                              std::to_string(offset) + " past the end of '" + path_ + "' (" +
                                              std::to_string(size_) + " bytes)");
  }
  out.resize(static_cast<std::size_t>(size));
  std::uint64_t done = 0;
  while (done < size) {
    const ssize_t n = ::pread(fd_, out.data() + done, static_cast<std::size_t>(size - done),
                              static_cast<off_t>(offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return Status(StatusCode::kIoError, "read of '" + path_ + "' failed: " + Errno());
    done += static_cast<std::uint64_t>(n);
  }
  return Status::Ok();
}

BufferReadable::BufferReadable(const void* data, std::size_t size)
    : bytes_(static_cast<const std::byte*>(data), static_cast<const std::byte*>(data) + size) {}

Status BufferReadable::Read(std::uint64_t offset, std::uint64_t size, std::vector<std::byte>& out) {
  if (offset > bytes_.size() || size > bytes_.size() - offset) {
    return Status(StatusCode::kTruncated, "read of " + std::to_string(size) + " bytes at offset " +
                                              std::to_string(offset) + " past the end of the buffer (" +
                                              std::to_string(bytes_.size()) + " bytes)");
  }
  const auto begin = bytes_.begin() + static_cast<std::ptrdiff_t>(offset);
  out.assign(begin, begin + static_cast<std::ptrdiff_t>(size));
  return Status::Ok();
}

}  // namespace rover::mcap
