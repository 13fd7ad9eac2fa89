#pragma once
// A parser for the subset of OMG IDL 4 the project's contracts use: modules,
// structs, enums, sequences (bounded and unbounded), strings (bounded and
// unbounded), the basic types and the @key annotation. It builds a registry
// of fully qualified type descriptions ("fzm::msg::RangeScan") from which
// the CDR decoder works, so the logger can decode any recorded sample from
// the IDL text stored with it, without generated code.
//
// No DDS header here: this is the logger's core.

#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace fzm::logger {

// Malformed or unsupported IDL; the message names the file and line.
class IdlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Primitive {
  kBool,
  kOctet,
  kChar,
  kInt8,
  kUInt8,
  kInt16,
  kUInt16,
  kInt32,
  kUInt32,
  kInt64,
  kUInt64,
  kFloat32,
  kFloat64,
};

// Size (and CDR alignment) of a primitive in bytes.
std::size_t primitive_size(Primitive p);
const char* primitive_name(Primitive p);

struct TypeRef {
  enum class Kind { kPrimitive, kString, kSequence, kEnum, kStruct };
  Kind kind = Kind::kPrimitive;
  Primitive primitive = Primitive::kInt32;  // kPrimitive
  std::uint32_t bound = 0;                  // kString, kSequence: 0 = unbounded
  std::shared_ptr<const TypeRef> element;   // kSequence
  std::string name;                         // kEnum, kStruct: fully qualified
};

struct Field {
  std::string name;
  TypeRef type;
  bool key = false;
};

struct StructDef {
  std::string name;  // fully qualified, "fzm::msg::Pose2D"
  std::string file;  // where it was declared
  std::vector<Field> fields;
  bool keyed() const;
};

struct EnumDef {
  std::string name;
  std::string file;
  std::vector<std::string> enumerators;  // value = index
};

class TypeRegistry {
 public:
  // Adds the declarations of one IDL file. Types it uses must be declared
  // before (in this file or one parsed earlier): IDL's declare-before-use.
  // Preprocessor lines (#include) are skipped. Throws IdlError "file:line: ...".
  void parse(std::string_view text, std::string_view file);

  const StructDef* find_struct(std::string_view name) const;
  const EnumDef* find_enum(std::string_view name) const;
  // Structs in declaration order.
  const std::vector<std::string>& struct_names() const { return struct_order_; }

 private:
  friend class IdlParser;
  std::map<std::string, StructDef, std::less<>> structs_;
  std::map<std::string, EnumDef, std::less<>> enums_;
  std::vector<std::string> struct_order_;
};

// One IDL file of a schema set: name ("mobile") and text.
struct IdlFile {
  std::string name;
  std::string text;
};

// The files `file` includes (by `#include "x.idl"`), transitively, then the
// file itself, concatenated with the #include lines removed: one
// self-contained text a reader without a preprocessor (MCAP "omgidl",
// Foxglove) can parse. Throws IdlError on an include that is not in `files`.
std::string self_contained_idl(const std::vector<IdlFile>& files, std::string_view file);

// Parses every file in order into one registry.
TypeRegistry parse_all(const std::vector<IdlFile>& files);

}  // namespace fzm::logger
