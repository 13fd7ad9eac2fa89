// libFuzzer target: the planner's topological map files (services/planner/map).
#include <cstdint>
#include <string>

#include "fzm/config/error.hpp"
#include "fzm/planner/map.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto map = fzm::planner::parse_map(text, "fuzz.yaml");
    (void)map;
  } catch (const fzm::config::ConfigError&) {
  }
  return 0;
}
