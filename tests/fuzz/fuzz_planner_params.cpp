// libFuzzer target: the planner's parameter file (services/planner/geometric).
#include <cstdint>
#include <string>

#include "fzm/config/error.hpp"
#include "fzm/planner/params.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto p = fzm::planner::parse_params(text, FZM_SOURCE_DIR "/config/fuzz.yaml");
    (void)p;
  } catch (const fzm::config::ConfigError&) {
  }
  return 0;
}
