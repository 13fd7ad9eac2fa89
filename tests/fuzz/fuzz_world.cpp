// libFuzzer target: world and scenario files (sim/core's loader), then the
// simulation built from what loads (OctoMap, FCL, goals) and a few steps.
// A loader may refuse an input (config::ConfigError); it may not crash,
// hang or throw anything else.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "fzm/config/error.hpp"
#include "fzm/sim/loader.hpp"
#include "fzm/sim/simulation.hpp"

namespace {

// Keeps each run short: the simulation is built at a coarse OctoMap
// resolution (the same loop, a hundredth of the voxels; the cost limit
// itself is tested in tests/sim).
constexpr double kFuzzResolution_m = 0.5;

void exercise(fzm::sim::Scenario sc) {
  using namespace fzm::sim;
  sc.world.resolution_m = std::max(sc.world.resolution_m, kFuzzResolution_m);
  try {
    Simulation sim(std::move(sc));
    RangeScanData scan;
    for (int step = 0; step < 3; ++step) {
      sim.begin_step();
      for (std::size_t r = 0; r < sim.robots().size(); ++r) sim.scan(r, scan);
      for (std::size_t a = 0; a < sim.arms().size(); ++a) (void)sim.proximity(a);
      sim.advance();
    }
  } catch (const OctreeTooLarge&) {
    // Bounded and refused: what the limit is for (a coarsened world may still be over it).
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // A scenario names its world; a world file does not (one parse, not two).
  const bool scenario = text.rfind("world:", 0) == 0 || text.find("\nworld:") != std::string::npos;
  try {
    if (scenario) {
      exercise(fzm::sim::load_scenario_text(text, "fuzz.yaml", FZM_SOURCE_DIR "/scenarios/office"));
    } else {
      fzm::sim::Scenario sc;
      sc.world = fzm::sim::load_world_text(text, "fuzz.yaml");
      exercise(std::move(sc));
    }
  } catch (const fzm::config::ConfigError&) {
  }
  return 0;
}
