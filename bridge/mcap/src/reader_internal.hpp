#pragma once
// What the Reader's sources share (internal): the opcodes the record loops test, as the
// bytes they read, and the pieces of their error messages.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "rover/mcap/records.hpp"

namespace rover::mcap {

inline std::string At(std::uint64_t offset) { return " at offset " + std::to_string(offset); }

inline const std::uint8_t* U8(const std::vector<std::byte>& v) {
  return reinterpret_cast<const std::uint8_t*>(v.data());
}

inline constexpr auto kSchemaOp = static_cast<std::uint8_t>(Opcode::kSchema);
inline constexpr auto kChannelOp = static_cast<std::uint8_t>(Opcode::kChannel);
inline constexpr auto kMessageOp = static_cast<std::uint8_t>(Opcode::kMessage);
inline constexpr auto kChunkOp = static_cast<std::uint8_t>(Opcode::kChunk);

}  // namespace rover::mcap
