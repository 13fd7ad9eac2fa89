// The simulator's step cost, each beside the bare peer it is judged
// against, measured in the same run; ratios printed at the end.
//   mobile step (16 beams to 5 m in the office, kinematics, collision)
//       vs 16 bare OctoMap castRay calls from the same pose    target <= 1.3x
//   arm 3-link proximity + collision vs one FCL capsule-box distance
//       (absolute target <= 20 us)
//   cost table: robots x obstacles (1..64 x 10..1000), sub-linear in obstacles
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <numbers>
#include <random>
#include <string>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/narrowphase/distance.h>
#include <octomap/OcTree.h>

#include "fzm/sim/loader.hpp"
#include "fzm/sim/simulation.hpp"

namespace {

using namespace fzm::sim;
namespace fs = std::filesystem;

fs::path source_dir() {
  if (const char* d = std::getenv("FZM_SOURCE_DIR")) return d;
  return FZM_BENCH_SOURCE_DIR;
}

Scenario office() {
  auto sc = load_scenario_file((source_dir() / "scenarios/office/exp3.yaml").string());
  sc.world.robots[0].start = {14.0, 3.5, 0.3};  // middle of R3: beams of every length
  return sc;
}

void BM_BareCastRay16(benchmark::State& state) {
  Simulation sim(office());
  const octomap::OcTree& tree = *sim.model().octree();
  const auto pose = sim.robots()[0].pose();
  std::size_t hits = 0;
  for (auto _ : state) {
    for (int i = 0; i < 16; ++i) {
      const double a = pose.theta - std::numbers::pi + i * (2.0 * std::numbers::pi / 16);
      octomap::point3d end;
      hits += tree.castRay(
          octomap::point3d(static_cast<float>(pose.x), static_cast<float>(pose.y), 0.3f),
          octomap::point3d(static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)), 0.0f), end, true,
          5.0);
    }
  }
  state.counters["hits/ring"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_BareCastRay16);

// The office's robot is omni (scenarios/office/world.yaml); the unicycle
// row is the same robot with the model before issue 18 (90 deg/s).
void BM_MobileStep(benchmark::State& state, Kinematics kinematics) {
  Scenario sc = office();
  sc.world.robots[0].kinematics = kinematics;
  if (kinematics == Kinematics::kUnicycle) sc.world.robots[0].max_turn_rate_radps = std::numbers::pi / 2;
  Simulation sim(sc);
  RangeScanData scan;
  std::size_t finite = 0;
  for (auto _ : state) {
    sim.scan(0, scan);
    for (double r : scan.ranges_m) finite += std::isfinite(r);
    // Circle slowly on the spot: the pose changes every step.
    sim.command_robot(0, {sim.step(), 0.05, sim.robots()[0].speed() < 0.2 ? 0.02 : 0.0, 1.0});
    benchmark::DoNotOptimize(sim.advance());
  }
  state.counters["returns/ring"] = static_cast<double>(finite) / static_cast<double>(state.iterations());
  state.counters["collisions"] = sim.collision_count();
}
BENCHMARK_CAPTURE(BM_MobileStep, omni, Kinematics::kOmni);
BENCHMARK_CAPTURE(BM_MobileStep, unicycle, Kinematics::kUnicycle);

void BM_FclCapsuleBoxDistance(benchmark::State& state) {
  fcl::CollisionObjectd capsule(std::make_shared<fcl::Capsuled>(0.03, 0.375));
  fcl::Transform3d t = fcl::Transform3d::Identity();
  t.translation() = Eigen::Vector3d(0.8, 0.3, 0.3);
  fcl::CollisionObjectd box(std::make_shared<fcl::Boxd>(0.1, 0.1, 0.6), t);
  fcl::DistanceRequestd req(true, false);
  double sum = 0.0;
  for (auto _ : state) {
    fcl::DistanceResultd res;
    fcl::distance(&capsule, &box, req, res);
    sum += res.min_distance;
  }
  state.counters["distance_m"] = sum / static_cast<double>(state.iterations());
}
BENCHMARK(BM_FclCapsuleBoxDistance);

void arm_bench(benchmark::State& state, const char* file) {
  Simulation sim(load_scenario_file((source_dir() / "scenarios/arm" / file).string()));
  std::vector<double> q = sim.arms()[0].position();
  std::size_t detected = 0;
  int k = 0;
  for (auto _ : state) {
    // A new configuration each time (defeats the per-step cache), sweeping
    // the straight path the constellations block.
    q[0] = -1.5 + 3.0 * ((k % 200) / 200.0);
    q[1] = -q[0];
    ++k;
    sim.place_arm(0, q);
    for (const auto& link : sim.proximity(0)) detected += link.left_detected + link.right_detected;
  }
  state.counters["detections/step"] = static_cast<double>(detected) / static_cast<double>(state.iterations());
}
void BM_ArmProximityCollision_a(benchmark::State& s) {
  arm_bench(s, "adept_a.yaml");
}
void BM_ArmProximityCollision_b(benchmark::State& s) {
  arm_bench(s, "adept_b.yaml");
}
void BM_ArmProximityCollision_c(benchmark::State& s) {
  arm_bench(s, "adept_c.yaml");
}
BENCHMARK(BM_ArmProximityCollision_a)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ArmProximityCollision_b)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ArmProximityCollision_c)->Unit(benchmark::kMicrosecond);

// A 40 x 40 m hall with `obstacles` random boxes and posts (a tenth of them
// moving), and `robots` robots with 16-beam rings, all stepping.
Scenario field(int obstacles, int robots) {
  Scenario sc;
  sc.name = "field";
  auto& w = sc.world;
  w.walls = {{"s", {0, 0}, {40, 0}, 0.1, 1.0},
             {"n", {0, 40}, {40, 40}, 0.1, 1.0},
             {"w", {0, 0}, {0, 40}, 0.1, 1.0},
             {"e", {40, 0}, {40, 40}, 0.1, 1.0}};
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> pos(1.0, 39.0), size(0.2, 0.8), angle(-3.14, 3.14);
  for (int i = 0; i < obstacles; ++i) {
    Shape s;
    if (i % 2) {
      s.kind = ShapeKind::kCylinder;
      s.radius_m = 0.5 * size(rng);
    } else {
      s.size_x_m = size(rng);
      s.size_y_m = size(rng);
    }
    if (i % 10 == 9) {
      MovingObstacle m;
      m.id = "m" + std::to_string(i);
      m.shape = s;
      const Vec2 a{pos(rng), pos(rng)}, b{pos(rng), pos(rng)};
      m.path = {a, b};
      m.speed_mps = 0.3;
      m.loop = true;
      w.moving_obstacles.push_back(m);
    } else {
      w.obstacles.push_back({"o" + std::to_string(i), s, {pos(rng), pos(rng), angle(rng)}});
    }
  }
  for (int r = 0; r < robots; ++r) {
    RobotSpec spec;
    spec.id = "r" + std::to_string(r);
    spec.start = {2.0 + 4.5 * (r % 8), 2.0 + 4.5 * (r / 8), 0.0};
    spec.radius_m = 0.3;
    w.robots.push_back(spec);
  }
  return sc;
}

void BM_Field(benchmark::State& state) {
  const int obstacles = static_cast<int>(state.range(0)), robots = static_cast<int>(state.range(1));
  Simulation sim(field(obstacles, robots));
  RangeScanData scan;
  for (auto _ : state) {
    for (std::size_t r = 0; r < sim.robots().size(); ++r) {
      sim.scan(r, scan);
      sim.command_robot(r, {sim.step(), 0.05, sim.robots()[r].speed() < 0.2 ? 0.02 : 0.0, 1.0});
    }
    benchmark::DoNotOptimize(sim.advance());
  }
  state.counters["us/robot"] =
      benchmark::Counter(static_cast<double>(robots) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Field)
    ->ArgsProduct({{10, 100, 1000}, {1, 8, 64}})
    ->ArgNames({"obstacles", "robots"})
    ->Unit(benchmark::kMicrosecond);

// Keeps each benchmark's mean real time per iteration, for the ratios.
class Recorder : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& r : runs) {
      if (r.run_type == Run::RT_Iteration && !r.error_occurred) {
        seconds[r.benchmark_name()] = r.real_accumulated_time / static_cast<double>(r.iterations);
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  std::map<std::string, double> seconds;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  Recorder rec;
  benchmark::RunSpecifiedBenchmarks(&rec);
  auto& s = rec.seconds;
  auto have = [&](const char* n) { return s.count(n) > 0; };
  std::printf("\n== ratios (same run) ==\n");
  for (const char* n : {"BM_MobileStep/omni", "BM_MobileStep/unicycle"}) {
    if (have(n) && have("BM_BareCastRay16")) {
      std::printf("%s / 16 bare castRay: %.2f us / %.2f us = %.2fx (target <= 1.30x); %.0f steps/s\n", n,
                  s[n] * 1e6, s["BM_BareCastRay16"] * 1e6, s[n] / s["BM_BareCastRay16"], 1.0 / s[n]);
    }
  }
  for (const char* n :
       {"BM_ArmProximityCollision_a", "BM_ArmProximityCollision_b", "BM_ArmProximityCollision_c"}) {
    if (have(n) && have("BM_FclCapsuleBoxDistance")) {
      std::printf("%s: %.2f us (target <= 20 us) = %.1fx one FCL capsule-box distance (%.2f us)\n", n,
                  s[n] * 1e6, s[n] / s["BM_FclCapsuleBoxDistance"], s["BM_FclCapsuleBoxDistance"] * 1e6);
    }
  }
  std::printf("\nfield step cost, us per step (us per robot):\n%10s", "obstacles");
  for (int r : {1, 8, 64}) std::printf("  %8d robot%s    ", r, r == 1 ? " " : "s");
  std::printf("\n");
  for (int o : {10, 100, 1000}) {
    std::printf("%10d", o);
    for (int r : {1, 8, 64}) {
      const std::string n = "BM_Field/obstacles:" + std::to_string(o) + "/robots:" + std::to_string(r);
      if (have(n.c_str()))
        std::printf("  %9.1f (%6.1f)", s[n] * 1e6, s[n] * 1e6 / r);
      else
        std::printf("  %18s", "-");
    }
    std::printf("\n");
  }
  const std::string lo = "BM_Field/obstacles:10/robots:1", hi = "BM_Field/obstacles:1000/robots:1";
  if (have(lo.c_str()) && have(hi.c_str())) {
    std::printf("growth 10 -> 1000 obstacles (1 robot): %.2fx for 100x the obstacles\n", s[hi] / s[lo]);
  }
  benchmark::Shutdown();
  return 0;
}
