// Evaluation allocates nothing: global operator new is counted while the
// shipped controllers (and centroid variants) are evaluated.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include "fzm/fuzzy/io.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

// GCC flags free() of memory from operator new even inside the replacement
// pair itself, which is exactly the intended malloc/free pairing here.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
#pragma GCC diagnostic pop

namespace fzm::fuzzy {
namespace {

TEST(Allocation, EvaluateAllocatesNothing) {
  const std::string dir = std::string(FZM_SOURCE_DIR) + "/config/controllers/";
  std::vector<Controller> controllers;
  for (const char* f :
       {"steering.yaml", "velocity.yaml", "arm_link1.yaml", "arm_link2.yaml", "arm_link3.yaml"}) {
    controllers.push_back(load_controller(dir + f));
    Model m = load_model(dir + f);
    if (m.kind == EngineKind::Mamdani) {
      m.outputs[0].defuzzifier = Defuzzifier::Centroid;
      controllers.emplace_back(m);
      controllers.emplace_back(m, CompileOptions{false});
    }
  }
  std::mt19937_64 rng(1);
  std::vector<std::vector<double>> inputs;
  for (const Controller& c : controllers) {
    std::vector<double> in;
    for (const auto& v : c.model().inputs)
      in.push_back(std::uniform_real_distribution<double>(v.min, v.max)(rng));
    inputs.push_back(in);
  }
  double out[4];
  g_allocations = 0;
  g_counting = true;
  for (int k = 0; k < 200; ++k) {
    for (std::size_t i = 0; i < controllers.size(); ++i) {
      for (double& x : inputs[i]) x = x * 0.9 + 0.05 * static_cast<double>(k % 7);
      controllers[i].evaluate(inputs[i], std::span<double>(out, controllers[i].output_count()));
    }
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  // The counter does count: one allocation while counting is on is seen.
  g_counting = true;
  void* probe = ::operator new(16);  // a direct call, which cannot be elided
  g_counting = false;
  ::operator delete(probe);
  EXPECT_EQ(g_allocations.load(), 1);
}

}  // namespace
}  // namespace fzm::fuzzy
