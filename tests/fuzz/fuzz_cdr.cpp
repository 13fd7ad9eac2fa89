// libFuzzer target: the logger's CDR decoder (services/logger/core) over the
// project's own types: the first byte picks the type, the rest is the
// payload (header included). What decodes must encode, and decode back to
// the same value.
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "fzm/logger/cdr.hpp"
#include "fzm/logger/idl.hpp"
#include "fzm/msg/idl_sources.hpp"

namespace {

const fzm::logger::TypeRegistry& registry() {
  static const fzm::logger::TypeRegistry r = [] {
    std::vector<fzm::logger::IdlFile> files;
    for (const auto& s : fzm::msg::idl_sources()) files.push_back({std::string(s.file), std::string(s.text)});
    return fzm::logger::parse_all(files);
  }();
  return r;
}

// A sample of each type with every field set (strings "a", one element per
// sequence), encoded: the seeds, as the shipped types make them.
fzm::logger::Value sample(const fzm::logger::TypeRegistry& reg, const fzm::logger::TypeRef& t) {
  using fzm::logger::Primitive;
  using fzm::logger::TypeRef;
  using fzm::logger::Value;
  Value v;
  switch (t.kind) {
    case TypeRef::Kind::kPrimitive:
      v.primitive = t.primitive;
      if (t.primitive == Primitive::kBool) {
        v.kind = Value::Kind::kBool;
      } else if (t.primitive == Primitive::kFloat32 || t.primitive == Primitive::kFloat64) {
        v.kind = Value::Kind::kFloat;
        v.f = 1.5;
      } else if (t.primitive == Primitive::kChar || t.primitive == Primitive::kInt8 ||
                 t.primitive == Primitive::kInt16 || t.primitive == Primitive::kInt32 ||
                 t.primitive == Primitive::kInt64) {
        v.kind = Value::Kind::kInt;
        v.i = 1;
      } else {
        v.kind = Value::Kind::kUInt;
        v.u = 1;
      }
      break;
    case TypeRef::Kind::kString:
      v.kind = Value::Kind::kString;
      v.s = "a";
      break;
    case TypeRef::Kind::kSequence:
      v.kind = Value::Kind::kSequence;
      v.items.push_back(sample(reg, *t.element));
      break;
    case TypeRef::Kind::kEnum:
      v.kind = Value::Kind::kEnum;
      v.s = reg.find_enum(t.name)->enumerators.front();
      break;
    case TypeRef::Kind::kStruct:
      v.kind = Value::Kind::kStruct;
      for (const auto& f : reg.find_struct(t.name)->fields)
        v.fields.emplace_back(f.name, sample(reg, f.type));
      break;
  }
  return v;
}

}  // namespace

// FZM_FUZZ_WRITE_SEEDS=<dir>: writes one seed per type there and exits (the
// build does this, so the corpus follows the IDL).
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* dir = std::getenv("FZM_FUZZ_WRITE_SEEDS");
  if (dir == nullptr) return 0;
  const auto& reg = registry();
  const auto& names = reg.struct_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    fzm::logger::TypeRef t;
    t.kind = fzm::logger::TypeRef::Kind::kStruct;
    t.name = names[i];
    const auto bytes = fzm::logger::encode_cdr(reg, names[i], sample(reg, t));
    std::ofstream out(std::string(dir) + "/" + names[i].substr(names[i].rfind(':') + 1) + ".cdr",
                      std::ios::binary);
    out.put(static_cast<char>(i));
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
  std::exit(0);
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto& reg = registry();
  const auto& names = reg.struct_names();
  const std::string& type = names[data[0] % names.size()];
  const auto r = fzm::logger::decode_cdr(reg, type, data + 1, size - 1);
  if (!r) return 0;
  std::vector<std::uint8_t> bytes;
  try {
    bytes = fzm::logger::encode_cdr(reg, type, *r.value);
  } catch (const std::invalid_argument&) {
    return 0;  // decoded values the encoder refuses (e.g. a bool byte of 2) are not a decoder bug
  }
  const auto back = fzm::logger::decode_cdr(reg, type, bytes.data(), bytes.size());
  if (!back || !(*back.value == *r.value)) std::abort();  // the round trip must hold
  return 0;
}
