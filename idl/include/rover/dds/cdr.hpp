#pragma once
// A generated type decoded from CDR bytes as DDS carries them (the 4-byte encapsulation
// header first): what a raw reader or a WebSocket client hands over, turned into the
// contract's type. kInvalidArgument says why bytes do not decode.
//
//   ROVER_ASSIGN_OR_RETURN(const auto estop, dds::FromCdr<rover::msg::EmergencyStop>(data, size));
#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

#include "rover/common/status.hpp"

namespace rover::dds {

template <class T>
Result<T> FromCdr(const std::byte* data, std::size_t size) {
  if (size < 4) {
    return Status(StatusCode::kInvalidArgument, "cdr message shorter than its 4-byte encapsulation header");
  }
  const auto kind = std::to_integer<std::uint8_t>(data[1]);
  if (std::to_integer<std::uint8_t>(data[0]) != 0 || kind > 1) {
    return Status(StatusCode::kInvalidArgument,
                  "cdr message: unsupported encapsulation (plain CDR, big or little endian, expected)");
  }
  // FastBuffer only reads through the pointer (Cdr::deserialize never writes).
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(const_cast<std::byte*>(data)), size);
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  T value;
  try {
    cdr.read_encapsulation();
    value.deserialize(cdr);
  } catch (const std::exception& e) {
    return Status(StatusCode::kInvalidArgument, std::string("cdr message does not decode: ") + e.what());
  }
  return value;
}

}  // namespace rover::dds
