#include "fzm/logger/cdr.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace fzm::logger {

const Value* Value::field(std::string_view name) const {
  for (const auto& [n, v] : fields) {
    if (n == name) return &v;
  }
  return nullptr;
}

bool Value::operator==(const Value& o) const {
  if (kind != o.kind) return false;
  switch (kind) {
    case Kind::kBool:
      return b == o.b;
    case Kind::kInt:
      return i == o.i;
    case Kind::kUInt:
      return u == o.u;
    case Kind::kFloat:
      return (std::isnan(f) && std::isnan(o.f)) ||
             std::bit_cast<std::uint64_t>(f) == std::bit_cast<std::uint64_t>(o.f);
    case Kind::kString:
      return s == o.s;
    case Kind::kEnum:
      return enum_index == o.enum_index && s == o.s;
    case Kind::kStruct:
      return fields == o.fields;
    case Kind::kSequence:
      return items == o.items;
  }
  return false;
}

namespace {

constexpr std::size_t kHeader = 4;
// Nesting beyond this is malformed IDL (recursion through sequences).
constexpr int kMaxDepth = 64;

class DecodeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Decoder {
 public:
  Decoder(const TypeRegistry& registry, const std::uint8_t* data, std::size_t size)
      : registry_(registry), data_(data), size_(size) {
    if (size < kHeader) throw DecodeError("payload shorter than the 4-byte encapsulation header");
    if (data[0] != 0 || (data[1] != 0 && data[1] != 1)) {
      throw DecodeError("unsupported encapsulation 0x" + hex(data[0]) + hex(data[1]) +
                        " (only plain CDR_BE/CDR_LE)");
    }
    little_ = data[1] == 1;
    pos_ = kHeader;
  }

  Value read_struct(const StructDef& def, int depth) {
    if (depth > kMaxDepth) throw DecodeError("nesting too deep");
    Value v;
    v.kind = Value::Kind::kStruct;
    v.fields.reserve(def.fields.size());
    for (const auto& f : def.fields) {
      try {
        v.fields.emplace_back(f.name, read(f.type, depth + 1));
      } catch (const DecodeError& e) {
        throw DecodeError(f.name + ": " + e.what());
      }
    }
    return v;
  }

  std::size_t position() const { return pos_; }

 private:
  static std::string hex(std::uint8_t b) {
    static const char* digits = "0123456789abcdef";
    return {digits[b >> 4], digits[b & 15]};
  }

  void align(std::size_t n) {
    const auto rel = pos_ - kHeader;
    pos_ += (n - rel % n) % n;
  }
  const std::uint8_t* take(std::size_t n) {
    if (pos_ > size_ || size_ - pos_ < n) {
      throw DecodeError("truncated at byte " + std::to_string(pos_) + " (need " + std::to_string(n) +
                        " more)");
    }
    const auto* p = data_ + pos_;
    pos_ += n;
    return p;
  }
  template <class U>
  U raw(std::size_t n) {
    align(n);
    const auto* p = take(n);
    std::uint8_t bytes[8];
    std::memcpy(bytes, p, n);
    if (little_ != (std::endian::native == std::endian::little)) {
      for (std::size_t k = 0; k < n / 2; ++k) std::swap(bytes[k], bytes[n - 1 - k]);
    }
    U out{};
    std::memcpy(&out, bytes, n);
    return out;
  }
  std::uint32_t u32() { return raw<std::uint32_t>(4); }

  Value read_primitive(Primitive p) {
    Value v;
    v.primitive = p;
    switch (p) {
      case Primitive::kBool: {
        const auto b = *take(1);
        if (b > 1) throw DecodeError("boolean byte " + std::to_string(b));
        v.kind = Value::Kind::kBool;
        v.b = b == 1;
        break;
      }
      case Primitive::kOctet:
      case Primitive::kUInt8:
        v.kind = Value::Kind::kUInt;
        v.u = *take(1);
        break;
      case Primitive::kChar:
      case Primitive::kInt8:
        v.kind = Value::Kind::kInt;
        v.i = static_cast<std::int8_t>(*take(1));
        break;
      case Primitive::kInt16:
        v.kind = Value::Kind::kInt;
        v.i = raw<std::int16_t>(2);
        break;
      case Primitive::kUInt16:
        v.kind = Value::Kind::kUInt;
        v.u = raw<std::uint16_t>(2);
        break;
      case Primitive::kInt32:
        v.kind = Value::Kind::kInt;
        v.i = raw<std::int32_t>(4);
        break;
      case Primitive::kUInt32:
        v.kind = Value::Kind::kUInt;
        v.u = raw<std::uint32_t>(4);
        break;
      case Primitive::kInt64:
        v.kind = Value::Kind::kInt;
        v.i = raw<std::int64_t>(8);
        break;
      case Primitive::kUInt64:
        v.kind = Value::Kind::kUInt;
        v.u = raw<std::uint64_t>(8);
        break;
      case Primitive::kFloat32:
        v.kind = Value::Kind::kFloat;
        v.f = raw<float>(4);
        break;
      case Primitive::kFloat64:
        v.kind = Value::Kind::kFloat;
        v.f = raw<double>(8);
        break;
    }
    return v;
  }

  Value read(const TypeRef& t, int depth) {
    switch (t.kind) {
      case TypeRef::Kind::kPrimitive:
        return read_primitive(t.primitive);
      case TypeRef::Kind::kString: {
        const auto n = u32();
        Value v;
        v.kind = Value::Kind::kString;
        if (n == 0) return v;  // tolerated: some writers send 0 for an empty string
        const auto* p = take(n);
        if (p[n - 1] != 0) throw DecodeError("string not NUL-terminated");
        v.s.assign(reinterpret_cast<const char*>(p), n - 1);
        if (t.bound != 0 && v.s.size() > t.bound) {
          throw DecodeError("string of " + std::to_string(v.s.size()) + " chars exceeds bound " +
                            std::to_string(t.bound));
        }
        return v;
      }
      case TypeRef::Kind::kSequence: {
        const auto n = u32();
        if (t.bound != 0 && n > t.bound) {
          throw DecodeError("sequence of " + std::to_string(n) + " exceeds bound " + std::to_string(t.bound));
        }
        // Every element takes at least one byte: reject absurd counts early.
        if (n > size_ - std::min(pos_, size_))
          throw DecodeError("sequence count " + std::to_string(n) + " too large");
        Value v;
        v.kind = Value::Kind::kSequence;
        v.items.reserve(n);
        for (std::uint32_t k = 0; k < n; ++k) v.items.push_back(read(*t.element, depth + 1));
        return v;
      }
      case TypeRef::Kind::kEnum: {
        const auto* def = registry_.find_enum(t.name);
        if (def == nullptr) throw DecodeError("unknown enum " + t.name);
        const auto index = u32();
        if (index >= def->enumerators.size()) {
          throw DecodeError("value " + std::to_string(index) + " is not an enumerator of " + t.name);
        }
        Value v;
        v.kind = Value::Kind::kEnum;
        v.enum_index = index;
        v.s = def->enumerators[index];
        return v;
      }
      case TypeRef::Kind::kStruct: {
        const auto* def = registry_.find_struct(t.name);
        if (def == nullptr) throw DecodeError("unknown struct " + t.name);
        return read_struct(*def, depth);
      }
    }
    throw DecodeError("bad type reference");
  }

  const TypeRegistry& registry_;
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  bool little_ = true;
};

class Encoder {
 public:
  Encoder(const TypeRegistry& registry, bool little) : registry_(registry), little_(little) {
    out_ = {0, static_cast<std::uint8_t>(little ? 1 : 0), 0, 0};
  }

  void write_struct(const StructDef& def, const Value& v) {
    if (v.kind != Value::Kind::kStruct || v.fields.size() != def.fields.size()) {
      throw std::invalid_argument(def.name + ": value is not a struct with " +
                                  std::to_string(def.fields.size()) + " members");
    }
    for (std::size_t k = 0; k < def.fields.size(); ++k) {
      if (v.fields[k].first != def.fields[k].name) {
        throw std::invalid_argument(def.name + ": member " + std::to_string(k) + " is '" + v.fields[k].first +
                                    "', expected '" + def.fields[k].name + "'");
      }
      write(def.fields[k].type, v.fields[k].second, def.name + "." + def.fields[k].name);
    }
  }

  std::vector<std::uint8_t> take() { return std::move(out_); }

 private:
  void align(std::size_t n) {
    const auto rel = out_.size() - kHeader;
    out_.resize(out_.size() + (n - rel % n) % n, 0);
  }
  template <class U>
  void raw(U x) {
    constexpr auto n = sizeof(U);
    align(n);
    std::uint8_t bytes[n];
    std::memcpy(bytes, &x, n);
    if (little_ != (std::endian::native == std::endian::little)) {
      for (std::size_t k = 0; k < n / 2; ++k) std::swap(bytes[k], bytes[n - 1 - k]);
    }
    out_.insert(out_.end(), bytes, bytes + n);
  }
  static void need(bool ok, const std::string& where, const char* what) {
    if (!ok) throw std::invalid_argument(where + ": " + what);
  }

  void write(const TypeRef& t, const Value& v, const std::string& where) {
    switch (t.kind) {
      case TypeRef::Kind::kPrimitive: {
        const auto p = t.primitive;
        switch (p) {
          case Primitive::kBool:
            need(v.kind == Value::Kind::kBool, where, "expected a boolean");
            out_.push_back(v.b ? 1 : 0);
            return;
          case Primitive::kFloat32:
            need(v.kind == Value::Kind::kFloat, where, "expected a float");
            raw(static_cast<float>(v.f));
            return;
          case Primitive::kFloat64:
            need(v.kind == Value::Kind::kFloat, where, "expected a double");
            raw(v.f);
            return;
          default:
            break;
        }
        const bool is_signed = p == Primitive::kChar || p == Primitive::kInt8 || p == Primitive::kInt16 ||
                               p == Primitive::kInt32 || p == Primitive::kInt64;
        need(v.kind == (is_signed ? Value::Kind::kInt : Value::Kind::kUInt), where,
             is_signed ? "expected a signed integer" : "expected an unsigned integer");
        switch (p) {
          case Primitive::kOctet:
          case Primitive::kUInt8:
            out_.push_back(static_cast<std::uint8_t>(v.u));
            return;
          case Primitive::kChar:
          case Primitive::kInt8:
            out_.push_back(static_cast<std::uint8_t>(static_cast<std::int8_t>(v.i)));
            return;
          case Primitive::kInt16:
            raw(static_cast<std::int16_t>(v.i));
            return;
          case Primitive::kUInt16:
            raw(static_cast<std::uint16_t>(v.u));
            return;
          case Primitive::kInt32:
            raw(static_cast<std::int32_t>(v.i));
            return;
          case Primitive::kUInt32:
            raw(static_cast<std::uint32_t>(v.u));
            return;
          case Primitive::kInt64:
            raw(v.i);
            return;
          case Primitive::kUInt64:
            raw(v.u);
            return;
          default:
            return;
        }
      }
      case TypeRef::Kind::kString:
        need(v.kind == Value::Kind::kString, where, "expected a string");
        need(t.bound == 0 || v.s.size() <= t.bound, where, "string exceeds its bound");
        need(v.s.find('\0') == std::string::npos, where, "string holds a NUL");
        raw(static_cast<std::uint32_t>(v.s.size() + 1));
        out_.insert(out_.end(), v.s.begin(), v.s.end());
        out_.push_back(0);
        return;
      case TypeRef::Kind::kSequence:
        need(v.kind == Value::Kind::kSequence, where, "expected a sequence");
        need(t.bound == 0 || v.items.size() <= t.bound, where, "sequence exceeds its bound");
        raw(static_cast<std::uint32_t>(v.items.size()));
        for (const auto& item : v.items) write(*t.element, item, where + "[]");
        return;
      case TypeRef::Kind::kEnum: {
        need(v.kind == Value::Kind::kEnum, where, "expected an enumerator");
        const auto* def = registry_.find_enum(t.name);
        need(def != nullptr && v.enum_index < def->enumerators.size(), where, "unknown enumerator");
        raw(v.enum_index);
        return;
      }
      case TypeRef::Kind::kStruct: {
        const auto* def = registry_.find_struct(t.name);
        need(def != nullptr, where, "unknown struct");
        write_struct(*def, v);
        return;
      }
    }
  }

  const TypeRegistry& registry_;
  bool little_;
  std::vector<std::uint8_t> out_;
};

}  // namespace

DecodeResult decode_cdr(const TypeRegistry& registry, std::string_view type_name, const std::uint8_t* data,
                        std::size_t size) {
  DecodeResult result;
  const auto* def = registry.find_struct(type_name);
  if (def == nullptr) {
    result.error = "unknown type " + std::string(type_name);
    return result;
  }
  try {
    Decoder decoder(registry, data, size);
    result.value = decoder.read_struct(*def, 0);
  } catch (const DecodeError& e) {
    result.error = std::string(type_name) + ": " + e.what();
  }
  return result;
}

std::vector<std::uint8_t> encode_cdr(const TypeRegistry& registry, std::string_view type_name,
                                     const Value& value, bool little_endian) {
  const auto* def = registry.find_struct(type_name);
  if (def == nullptr) throw std::invalid_argument("unknown type " + std::string(type_name));
  Encoder encoder(registry, little_endian);
  encoder.write_struct(*def, value);
  return encoder.take();
}

}  // namespace fzm::logger
