// libFuzzer target: the arm's parameter file (services/arm/core).
#include <cstdint>
#include <string>

#include "fzm/arm/params.hpp"
#include "fzm/config/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto p = fzm::arm::parse_params(text, FZM_SOURCE_DIR "/config/fuzz.yaml");
    fzm::arm::validate(p);  // what loads validates
  } catch (const fzm::config::ConfigError&) {
  }
  return 0;
}
