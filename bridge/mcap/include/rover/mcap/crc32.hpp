#pragma once
// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320), the checksum MCAP uses for
// chunks, the data section, the summary and attachments.
#include <cstddef>
#include <cstdint>

namespace rover::mcap {

/// Incremental CRC-32: Update() over consecutive pieces equals one Crc32() over all.
class Crc32Accumulator {
 public:
  void Update(const void* data, std::size_t size);
  [[nodiscard]] std::uint32_t Value() const { return state_ ^ 0xFFFFFFFFu; }
  void Reset() { state_ = 0xFFFFFFFFu; }

 private:
  std::uint32_t state_ = 0xFFFFFFFFu;
};

/// CRC-32 of one buffer; Crc32("123456789", 9) == 0xCBF43926.
[[nodiscard]] std::uint32_t Crc32(const void* data, std::size_t size);

}  // namespace rover::mcap
