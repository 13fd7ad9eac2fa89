// libFuzzer target: the fuzzy controller files, YAML and FLL (common/fuzzy).
// The first byte picks the format; what loads is compiled and evaluated at
// its inputs' ends, middle and NaN, and written back as FLL, which must load.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "fzm/config/error.hpp"
#include "fzm/fuzzy/controller.hpp"
#include "fzm/fuzzy/io.hpp"
#include "fzm/fuzzy/model.hpp"

namespace {

void exercise(const fzm::fuzzy::Model& model) {
  fzm::fuzzy::Controller c(model);
  std::vector<double> in(c.input_count()), out(c.output_count());
  for (int probe = 0; probe < 4; ++probe) {
    for (std::size_t i = 0; i < in.size(); ++i) {
      const auto& v = model.inputs[i];
      in[i] = probe == 0   ? v.min
              : probe == 1 ? v.max
              : probe == 2 ? 0.5 * (v.min + v.max)
                           : std::numeric_limits<double>::quiet_NaN();
    }
    c.evaluate(in, out);
  }
  const std::string fll = fzm::fuzzy::to_fll(model);
  (void)fzm::fuzzy::parse_fll(fll, "round-trip.fll");
}

}  // namespace

// FZM_FUZZ_WRITE_SEEDS=<dir>: writes the shipped controllers as FLL seeds
// there and exits (the build does this; the YAML seeds are the files).
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* dir = std::getenv("FZM_FUZZ_WRITE_SEEDS");
  if (dir == nullptr) return 0;
  for (const auto& entry : std::filesystem::directory_iterator(FZM_SOURCE_DIR "/config/controllers")) {
    if (entry.path().extension() != ".yaml") continue;
    std::ofstream out(std::string(dir) + "/" + entry.path().stem().string() + ".fll");
    out << '1' << fzm::fuzzy::to_fll(fzm::fuzzy::load_model(entry.path()));
  }
  std::exit(0);
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool fll = (data[0] & 1) != 0;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    exercise(fll ? fzm::fuzzy::parse_fll(text, "fuzz.fll") : fzm::fuzzy::parse_yaml(text, "fuzz.yaml"));
  } catch (const fzm::config::ConfigError&) {
  } catch (const fzm::fuzzy::ModelError&) {
  }
  return 0;
}
