#pragma once
// Generic CDR (XCDR1, as Fast CDR 1.0 writes it for Fast DDS 2.9) decoding
// and encoding driven by an IDL TypeRegistry: a serialized payload, with its
// 4-byte encapsulation header, becomes a Value tree and back.
//
// Layout (plain CDR, OMG CDR / XCDR version 1):
//   header: 2 bytes representation id (0x0000 CDR_BE, 0x0001 CDR_LE), 2 option bytes;
//   every primitive aligned to its own size (8-byte types to 8), measured from
//   the end of the header; strings as uint32 length including the NUL, the
//   bytes, the NUL; sequences as uint32 count then the elements; enums as
//   uint32; structs as their members in order, with no padding of their own.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fzm/logger/idl.hpp"

namespace fzm::logger {

struct Value {
  // Declared here, defaulted below: clang 14 with libstdc++ 12 cannot decide
  // whether a std::pair<std::string, Value> is default-constructible while
  // Value is still incomplete (the fuzz build, tests/fuzz).
  Value();
  enum class Kind { kBool, kInt, kUInt, kFloat, kString, kEnum, kStruct, kSequence };
  Kind kind = Kind::kInt;
  Primitive primitive = Primitive::kInt32;  // for kBool/kInt/kUInt/kFloat: the IDL type
  bool b = false;
  std::int64_t i = 0;
  std::uint64_t u = 0;
  double f = 0.0;
  std::string s;                                      // kString; kEnum: the enumerator's name
  std::uint32_t enum_index = 0;                       // kEnum
  std::vector<std::pair<std::string, Value>> fields;  // kStruct, in declaration order
  std::vector<Value> items;                           // kSequence

  // Member by name (kStruct); nullptr if absent.
  const Value* field(std::string_view name) const;
  // Exact equality (floats bitwise-equal or both NaN).
  bool operator==(const Value& other) const;
};

inline Value::Value() = default;

struct DecodeResult {
  std::optional<Value> value;
  std::string error;  // set when value is empty
  explicit operator bool() const { return value.has_value(); }
};

// Decodes one serialized sample (header included) of struct `type_name`.
// Malformed input is an error result, never an exception or a crash.
DecodeResult decode_cdr(const TypeRegistry& registry, std::string_view type_name, const std::uint8_t* data,
                        std::size_t size);

// Encodes `value` (a kStruct of `type_name`) with the header; throws
// std::invalid_argument when the value does not fit the type (wrong kind,
// bound exceeded, unknown enumerator).
std::vector<std::uint8_t> encode_cdr(const TypeRegistry& registry, std::string_view type_name,
                                     const Value& value, bool little_endian = true);

}  // namespace fzm::logger
