#pragma once
// Random values of any IDL struct, for round-trip tests (seeded: callers
// pass their own generator).
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "fzm/logger/cdr.hpp"

namespace fzm::logger::testing {

inline Value random_of(const TypeRegistry& registry, const TypeRef& t, std::mt19937_64& rng, int depth = 0);

inline Value random_value(const TypeRegistry& registry, const std::string& type, std::mt19937_64& rng,
                          int depth = 0) {
  const auto* def = registry.find_struct(type);
  if (def == nullptr) throw std::invalid_argument("no struct " + type);
  Value v;
  v.kind = Value::Kind::kStruct;
  for (const auto& f : def->fields)
    v.fields.emplace_back(f.name, random_of(registry, f.type, rng, depth + 1));
  return v;
}

inline Value random_of(const TypeRegistry& registry, const TypeRef& t, std::mt19937_64& rng, int depth) {
  auto pick = [&](std::uint64_t n) { return std::uniform_int_distribution<std::uint64_t>(0, n)(rng); };
  Value v;
  switch (t.kind) {
    case TypeRef::Kind::kPrimitive: {
      v.primitive = t.primitive;
      const auto bits = rng();
      switch (t.primitive) {
        case Primitive::kBool:
          v.kind = Value::Kind::kBool;
          v.b = (bits & 1) != 0;
          break;
        case Primitive::kOctet:
        case Primitive::kUInt8:
          v.kind = Value::Kind::kUInt;
          v.u = bits & 0xff;
          break;
        case Primitive::kChar:
        case Primitive::kInt8:
          v.kind = Value::Kind::kInt;
          v.i = static_cast<std::int8_t>(bits & 0xff);
          break;
        case Primitive::kInt16:
          v.kind = Value::Kind::kInt;
          v.i = static_cast<std::int16_t>(bits & 0xffff);
          break;
        case Primitive::kUInt16:
          v.kind = Value::Kind::kUInt;
          v.u = bits & 0xffff;
          break;
        case Primitive::kInt32:
          v.kind = Value::Kind::kInt;
          v.i = static_cast<std::int32_t>(bits & 0xffffffffU);
          break;
        case Primitive::kUInt32:
          v.kind = Value::Kind::kUInt;
          v.u = bits & 0xffffffffU;
          break;
        case Primitive::kInt64:
          v.kind = Value::Kind::kInt;
          v.i = static_cast<std::int64_t>(bits);
          break;
        case Primitive::kUInt64:
          v.kind = Value::Kind::kUInt;
          v.u = bits;
          break;
        case Primitive::kFloat32:
        case Primitive::kFloat64: {
          v.kind = Value::Kind::kFloat;
          const auto which = pick(9);
          double x = std::uniform_real_distribution<double>(-1e6, 1e6)(rng);
          if (which == 0) x = std::numeric_limits<double>::infinity();
          if (which == 1) x = -0.0;
          v.f = t.primitive == Primitive::kFloat32 ? static_cast<double>(static_cast<float>(x)) : x;
          break;
        }
      }
      return v;
    }
    case TypeRef::Kind::kString: {
      v.kind = Value::Kind::kString;
      const auto max = t.bound != 0 ? t.bound : 12U;
      const auto n = pick(3) == 0 ? 0 : pick(max);
      for (std::uint64_t k = 0; k < n; ++k) v.s.push_back(static_cast<char>(' ' + pick(94)));
      return v;
    }
    case TypeRef::Kind::kSequence: {
      v.kind = Value::Kind::kSequence;
      const std::uint64_t max = depth > 4 ? 1 : (t.bound != 0 ? std::min<std::uint64_t>(t.bound, 5) : 5);
      const auto n = pick(max);
      for (std::uint64_t k = 0; k < n; ++k)
        v.items.push_back(random_of(registry, *t.element, rng, depth + 1));
      return v;
    }
    case TypeRef::Kind::kEnum: {
      const auto* def = registry.find_enum(t.name);
      v.kind = Value::Kind::kEnum;
      v.enum_index = static_cast<std::uint32_t>(pick(def->enumerators.size() - 1));
      v.s = def->enumerators[v.enum_index];
      return v;
    }
    case TypeRef::Kind::kStruct:
      return random_value(registry, t.name, rng, depth);
  }
  return v;
}

}  // namespace fzm::logger::testing
