// libFuzzer target: the navigator's parameter file (services/navigator/core).
#include <cstdint>
#include <string>

#include "fzm/config/error.hpp"
#include "fzm/navigator/params.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto p = fzm::navigator::parse_params(text, "fuzz.yaml", FZM_SOURCE_DIR "/config");
    fzm::navigator::validate(p);  // what loads validates
  } catch (const fzm::config::ConfigError&) {
  }
  return 0;
}
