#include "rover/mcap/crc32.hpp"

#include <zlib.h>

namespace rover::mcap {

// zlib's crc32 is the same CRC (IEEE, reflected 0xEDB88320) and, with its interleaved
// ("braided") tables, about twice as fast as a slicing-by-8 loop here; chunk CRCs are a
// full pass over every byte read or written. zlib takes and returns the finished value,
// the accumulator keeps the inverted running state.
void Crc32Accumulator::Update(const void* data, std::size_t size) {
  const auto crc =
      static_cast<std::uint32_t>(::crc32_z(state_ ^ 0xFFFFFFFFu, static_cast<const Bytef*>(data), size));
  state_ = crc ^ 0xFFFFFFFFu;
}

std::uint32_t Crc32(const void* data, std::size_t size) {
  Crc32Accumulator acc;
  acc.Update(data, size);
  return acc.Value();
}

}  // namespace rover::mcap
