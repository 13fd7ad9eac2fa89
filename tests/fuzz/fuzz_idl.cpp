// libFuzzer target: the logger's IDL parser (services/logger/core).
#include <cstdint>
#include <string>

#include "fzm/logger/idl.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    fzm::logger::TypeRegistry registry;
    registry.parse(text, "fuzz.idl");
  } catch (const fzm::logger::IdlError&) {
  }
  return 0;
}
