#pragma once
// A recorded sample decoded with the generated type (fastddsgen's
// deserialize), for code that knows the type at compile time. `fzm log
// echo` decodes from the stored IDL instead (cdr.hpp) and needs no type.

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>

#include <cstddef>
#include <cstdint>

#include "fzm/logger/store.hpp"

namespace fzm::logger {

// False when the bytes are not a valid T (truncated, bad encapsulation).
template <class T>
bool decode_generated(const std::uint8_t* data, std::size_t size, T& out) {
  if (data == nullptr || size < 4) return false;
  // Fast CDR only reads through this pointer.
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(const_cast<std::uint8_t*>(data)), size);
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  try {
    cdr.read_encapsulation();
    out.deserialize(cdr);
    return true;
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;
  }
}

template <class T>
bool decode_generated(const StoredSample& s, T& out) {
  return decode_generated(s.data, s.size, out);
}

}  // namespace fzm::logger
