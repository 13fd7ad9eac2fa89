// One control step of the shipped 3-link arm controller (config/arm.yaml):
// every unit, both passes, superposed. fzm_arm_core beside fuzzylite 6 doing
// the same step with engines imported from fzm::fuzzy::to_fll of the same
// files. Target: <= 2 us per step for fzm.
#include <benchmark/benchmark.h>
#include <fl/Headers.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <random>

#include "fzm/arm/controller.hpp"
#include "fzm/arm/params.hpp"
#include "fzm/bench/cpu_time_collector.hpp"
#include "fzm/fuzzy/io.hpp"

namespace {

using fzm::arm::LinkSense;
constexpr std::size_t kScenes = 256;  // power of two
constexpr std::size_t kLinks = 3;

struct Scene {
  std::array<double, kLinks> dtheta;
  std::array<LinkSense, kLinks> senses;
};

const fzm::arm::ArmParams& params() {
  static const fzm::arm::ArmParams p =
      fzm::arm::load_params(std::filesystem::path(FZM_SOURCE_DIR) / "config" / "arm.yaml");
  return p;
}

// Seeded: joint errors over +-pi, each side detected half of the time within the 0.25 m horizon.
std::vector<Scene> scenes() {
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> angle(-3.0, 3.0), dist(0.0, 0.25), coin(0.0, 1.0);
  std::vector<Scene> out(kScenes);
  for (Scene& s : out) {
    for (std::size_t j = 0; j < kLinks; ++j) {
      s.dtheta[j] = angle(rng);
      LinkSense& l = s.senses[j];
      l.left_detected = coin(rng) < 0.5;
      l.left_m = l.left_detected ? -dist(rng) : -0.25;
      l.right_detected = coin(rng) < 0.5;
      l.right_m = l.right_detected ? dist(rng) : 0.25;
    }
  }
  return out;
}

// The same step with fuzzylite engines: inputs set by name, far values from
// the engine's own input ranges, both passes summed and clamped.
class FuzzyliteArm {
 public:
  explicit FuzzyliteArm(const fzm::arm::ArmParams& p)
      : propagation_(p.propagation), range_(p.propagation_range_m), gain_(p.output_gain) {
    for (std::size_t j = 0; j < p.controllers.size(); ++j) {
      Unit u;
      u.engine.reset(
          fl::FllImporter().fromString(fzm::fuzzy::to_fll(fzm::fuzzy::load_model(p.controllers[j]))));
      u.delta = u.engine->getInputVariable("delta_theta");
      u.distance.push_back(u.engine->getInputVariable("distance"));
      for (std::size_t k = j + 2; k <= p.controllers.size(); ++k) {
        u.distance.push_back(u.engine->getInputVariable("distal_distance_" + std::to_string(k)));
      }
      u.tau = u.engine->getOutputVariable(0);
      units_.push_back(std::move(u));
    }
  }

  void step(const Scene& s, std::array<double, kLinks>& tau) {
    for (std::size_t j = 0; j < units_.size(); ++j) {
      Unit& u = units_[j];
      double sum = 0.0;
      for (const bool left : {true, false}) {
        u.delta->setValue(s.dtheta[j]);
        for (std::size_t i = 0; i < u.distance.size(); ++i) {
          fl::InputVariable* in = u.distance[i];
          const LinkSense& l = s.senses[j + i];
          const double far = left ? in->getMinimum() : in->getMaximum();
          double v = far;
          const bool in_range = i == 0 || range_ <= 0.0 || (left ? -l.left_m : l.right_m) <= range_;
          if ((i == 0 || propagation_) && in_range) {
            if (left && l.left_detected) v = std::min(l.left_m, 0.0);
            if (!left && l.right_detected) v = std::max(l.right_m, 0.0);
          }
          in->setValue(v);
        }
        u.engine->process();
        const double t = u.tau->getValue();
        sum += std::isfinite(t) ? t : 0.0;
      }
      tau[j] = std::clamp(gain_ * sum, -1.0, 1.0);
    }
  }

 private:
  struct Unit {
    std::unique_ptr<fl::Engine> engine;
    fl::InputVariable* delta = nullptr;
    std::vector<fl::InputVariable*> distance;
    fl::OutputVariable* tau = nullptr;
  };
  bool propagation_;
  double range_;
  double gain_;
  std::vector<Unit> units_;
};

volatile double g_sink = 0;
std::map<std::string, std::vector<std::array<double, kLinks>>> g_results;

void bench_fzm(benchmark::State& state) {
  fzm::arm::ArmController arm(fzm::arm::load_units(params().controllers),
                              {.propagation = params().propagation,
                               .propagation_range_m = params().propagation_range_m,
                               .output_gain = params().output_gain});
  const auto all = scenes();
  std::array<double, kLinks> tau{};
  auto& results = g_results["fzm"];
  results.clear();
  for (const Scene& s : all) {
    arm.step(s.dtheta, s.senses, tau);
    results.push_back(tau);
  }
  std::size_t k = 0;
  for (auto _ : state) {
    arm.step(all[k].dtheta, all[k].senses, tau);
    g_sink = tau[0] + tau[1] + tau[2];
    k = (k + 1) & (kScenes - 1);
  }
}

void bench_fuzzylite(benchmark::State& state) {
  FuzzyliteArm arm(params());
  const auto all = scenes();
  std::array<double, kLinks> tau{};
  auto& results = g_results["fuzzylite"];
  results.clear();
  for (const Scene& s : all) {
    arm.step(s, tau);
    results.push_back(tau);
  }
  std::size_t k = 0;
  for (auto _ : state) {
    arm.step(all[k], tau);
    g_sink = tau[0] + tau[1] + tau[2];
    k = (k + 1) & (kScenes - 1);
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::RegisterBenchmark("arm_step/3_links/fzm", bench_fzm)->Unit(benchmark::kNanosecond);
  benchmark::RegisterBenchmark("arm_step/3_links/fuzzylite", bench_fuzzylite)->Unit(benchmark::kNanosecond);
  const auto measured = fzm::bench::run_benchmarks(argc, argv);
  if (!measured) return 1;
  const std::map<std::string, double>& ns = *measured;

  const auto f = ns.find("arm_step/3_links/fzm");
  const auto l = ns.find("arm_step/3_links/fuzzylite");
  if (f == ns.end() || l == ns.end()) return 0;  // filtered
  double max_diff = 0.0;
  const auto& a = g_results["fzm"];
  const auto& b = g_results["fuzzylite"];
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    for (std::size_t j = 0; j < kLinks; ++j) max_diff = std::max(max_diff, std::abs(a[i][j] - b[i][j]));
  }
  std::printf("\n| arm step (3 units x 2 passes, %zu scenes) | CPU ns/step |\n|---|---:|\n", kScenes);
  std::printf("| fzm_arm_core | %.0f |\n| fuzzylite 6 | %.0f |\n", f->second, l->second);
  std::printf("\nratio fuzzylite / fzm: %.1fx; target <= 2000 ns: %s; max |tau_fzm - tau_fuzzylite| = %.3g\n",
              l->second / f->second, f->second <= 2000.0 ? "met" : "NOT met", max_diff);
  return max_diff < 1e-9 ? 0 : 3;
}
