#include "rover/common/atomic_file.hpp"

#include <filesystem>
#include <fstream>

namespace rover {

Status WriteFileAtomically(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  const std::string tmp = path + ".tmp";
  const auto failed = [&tmp](std::string message) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    return Status(StatusCode::kIoError, std::move(message));
  };
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return Status(StatusCode::kIoError, "cannot write " + tmp);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) return failed("write failed: " + tmp);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) return failed("cannot rename " + tmp + ": " + ec.message());
  return Status::Ok();
}

}  // namespace rover
