// fzm vs fuzzylite 6 on the chapter's controllers, in one binary with the
// same 1024 seeded input vectors cycled through. The table uses CPU time per
// evaluation, which a loaded 2-core machine disturbs far less than wall time. Results are sunk into a
// volatile (not benchmark::DoNotOptimize on a double, which GCC 12
// miscompiles here, see TOOLCHAIN.md) and both engines' checksums over the
// same inputs are printed so the computed values are checked, not assumed.
// The *_general cases are fuzzylite's example engines (Debian's fuzzylite
// package) on fzm's general path; fuzzylite runs at its default macheps
// (1e-6), so their checksums may differ in the last digits.
//
//   fzm-bench-fuzzy [--benchmark_min_time=1]
#include <benchmark/benchmark.h>
#include <fl/Headers.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "fzm/bench/cpu_time_collector.hpp"
#include "fzm/fuzzy/io.hpp"

namespace {

using fzm::fuzzy::Controller;
using fzm::fuzzy::Model;

const std::string kConfig = std::string(FZM_SOURCE_DIR) + "/config/controllers/";
constexpr std::size_t kInputs = 1024;

struct Case {
  std::string name;
  Model model;
  fzm::fuzzy::CompileOptions options;
  std::string fll = {};  // fuzzylite reads this file's text (else our export)
};

Model with_centroid(Model m, int resolution) {
  m.outputs[0].defuzzifier = fzm::fuzzy::Defuzzifier::Centroid;
  m.outputs[0].resolution = resolution;
  return m;
}

Case example(const std::string& name, const std::string& file) {
  const std::string path = "/usr/share/doc/fuzzylite/examples/" + file;
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return {name, fzm::fuzzy::parse_fll(text.str(), path), {}, text.str()};
}

std::vector<Case> cases() {
  const Model steering = fzm::fuzzy::load_model(kConfig + "steering.yaml");
  const Model arm2 = fzm::fuzzy::load_model(kConfig + "arm_link2.yaml");
  const Model arm3 = fzm::fuzzy::load_model(kConfig + "arm_link3.yaml");
  return {
      {"steering_252_rules", steering, {}},
      {"steering_252_rules_rulelist", steering, {false}},
      {"velocity_20_rules", fzm::fuzzy::load_model(kConfig + "velocity.yaml"), {}},
      {"arm_link2_eq5", arm2, {}},
      {"arm_link3_eq5", arm3, {}},
      {"arm_link1_eq5", fzm::fuzzy::load_model(kConfig + "arm_link1.yaml"), {}},
      {"arm_link2_centroid100", with_centroid(arm2, 100), {}},
      {"arm_link3_centroid100", with_centroid(arm3, 100), {}},
      {"arm_link2_centroid1000", with_centroid(arm2, 1000), {}},
      // fuzzylite's example engines on fzm's general path (issue 21): all
      // term types with a centroid, two blocks with OR, Discrete sets with
      // hedges and chained outputs, Function terms with lock-previous.
      example("AllTerms_general", "mamdani/AllTerms.fll"),
      example("tipper_2_blocks_general", "hybrid/tipper.fll"),
      example("Laundry_general", "mamdani/Laundry.fll"),
      example("approximation_general", "takagi-sugeno/approximation.fll"),
  };
}

std::vector<std::vector<double>> inputs_for(const Model& m) {
  std::mt19937_64 rng(2026);
  std::vector<std::vector<double>> rows(kInputs, std::vector<double>(m.inputs.size()));
  for (auto& row : rows) {
    for (std::size_t i = 0; i < row.size(); ++i) {
      row[i] = std::uniform_real_distribution<double>(m.inputs[i].min, m.inputs[i].max)(rng);
    }
  }
  return rows;
}

volatile double g_sink = 0;
std::map<std::string, double> g_checksum;

void bench_fzm(benchmark::State& state, const Case& c) {
  Controller ctl(c.model, c.options);
  const auto rows = inputs_for(c.model);
  std::vector<double> out(ctl.output_count());  // the checksum is of output 0
  auto eval = [&](const std::vector<double>& r) {
    ctl.evaluate(r, out);
    return out[0];
  };
  double check = 0;
  for (const auto& r : rows) check += eval(r);
  g_checksum[c.name + "/fzm"] = check;
  std::size_t k = 0;
  for (auto _ : state) {
    g_sink = eval(rows[k]);
    k = (k + 1) & (kInputs - 1);
  }
  state.SetLabel(ctl.path() == fzm::fuzzy::EvalPath::Table   ? "table"
                 : ctl.path() == fzm::fuzzy::EvalPath::Rules ? "rules"
                                                             : "general");
}

void bench_fuzzylite(benchmark::State& state, const Case& c) {
  std::unique_ptr<fl::Engine> e(
      fl::FllImporter().fromString(c.fll.empty() ? fzm::fuzzy::to_fll(c.model) : c.fll));
  const auto rows = inputs_for(c.model);
  const std::size_t n = c.model.inputs.size();
  std::vector<fl::InputVariable*> in(n);
  for (std::size_t i = 0; i < n; ++i) in[i] = e->getInputVariable(i);
  fl::OutputVariable* out = e->getOutputVariable(0);
  auto eval = [&](const std::vector<double>& r) {
    for (std::size_t i = 0; i < n; ++i) in[i]->setValue(r[i]);
    e->process();
    return out->getValue();
  };
  double check = 0;
  for (const auto& r : rows) check += eval(r);
  g_checksum[c.name + "/fuzzylite"] = check;
  std::size_t k = 0;
  for (auto _ : state) {
    g_sink = eval(rows[k]);
    k = (k + 1) & (kInputs - 1);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<Case> all = cases();
  for (const Case& c : all) {
    benchmark::RegisterBenchmark((c.name + "/fzm").c_str(), bench_fzm, c)->Unit(benchmark::kNanosecond);
    if (c.name.find("rulelist") == std::string::npos)
      benchmark::RegisterBenchmark((c.name + "/fuzzylite").c_str(), bench_fuzzylite, c)
          ->Unit(benchmark::kNanosecond);
  }
  const auto measured = fzm::bench::run_benchmarks(argc, argv);
  if (!measured) return 1;
  const std::map<std::string, double>& ns = *measured;

  std::printf(
      "\n| controller | fzm CPU ns/eval | fuzzylite CPU ns/eval | speed-up | checksum fzm / fuzzylite (1024 "
      "inputs) |\n");
  std::printf("|---|---:|---:|---:|---|\n");
  for (const Case& c : all) {
    const auto f = ns.find(c.name + "/fzm");
    if (f == ns.end()) continue;
    const auto l = ns.find(c.name + "/fuzzylite");
    if (l == ns.end()) {
      std::printf("| %s | %.1f | | | %.12g |\n", c.name.c_str(), f->second, g_checksum[c.name + "/fzm"]);
      continue;
    }
    std::printf("| %s | %.1f | %.1f | %.0fx | %.12g / %.12g |\n", c.name.c_str(), f->second, l->second,
                l->second / f->second, g_checksum[c.name + "/fzm"], g_checksum[c.name + "/fuzzylite"]);
  }
  return 0;
}
