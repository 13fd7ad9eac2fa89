// One navigator step (scan reduction, goal angle, steering + velocity
// controllers, limits, stuck watch) for a 16- and a 64-beam ring, with the
// shipped parameters and controllers and the escape off: the chapter's
// step. Peer in the same run: the same step with fuzzylite 6 engines
// imported from fzm::fuzzy::to_fll of the same controller files (scan
// reduction shared). Targets: <= 1 us (16 beams), <= 3 us (64 beams).
// Beside them, the shipped step with the "plan" escape on, whose map takes
// in every scan, along a smooth path (the map's window rolls as the robot
// goes; random poses would move it every step): what the escape's memory
// adds to a step, without a target.
#include <benchmark/benchmark.h>
#include <fl/Headers.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <random>

#include "fzm/bench/cpu_time_collector.hpp"
#include "fzm/fuzzy/io.hpp"
#include "fzm/navigator/conventions.hpp"
#include "fzm/navigator/grid_planner.hpp"
#include "fzm/navigator/navigator.hpp"
#include "fzm/navigator/occupancy_memory.hpp"
#include "fzm/navigator/planned_escape.hpp"

namespace {

using namespace fzm::navigator;
constexpr std::size_t kScenes = 256;  // power of two

struct Scene {
  StepInput in;
  std::vector<float> ranges;
};

const NavigatorParams& shipped() {
  static const NavigatorParams p = load_params(std::string(FZM_SOURCE_DIR) + "/config/navigator.yaml");
  return p;
}

// The chapter's step: the shipped file with the escape off.
const NavigatorParams& params() {
  static const NavigatorParams p = [] {
    NavigatorParams q = shipped();
    q.escape.enabled = false;
    return q;
  }();
  return p;
}

// Seeded: poses in a 12 x 10 m hall, goal at (10.5, 5), each beam returning
// with probability 0.3 at 0.05..3 m.
std::vector<Scene> scenes(int beams) {
  std::mt19937_64 rng(20261214 + static_cast<unsigned>(beams));
  std::uniform_real_distribution<double> x(0.5, 11.5), y(0.5, 9.5), a(-std::numbers::pi, std::numbers::pi),
      v(0.0, 0.6), r(0.05, 3.0), coin(0.0, 1.0);
  std::vector<Scene> out(kScenes);
  for (std::size_t i = 0; i < kScenes; ++i) {
    Scene& s = out[i];
    s.ranges.resize(static_cast<std::size_t>(beams));
    for (float& b : s.ranges)
      b = coin(rng) < 0.3 ? static_cast<float>(r(rng)) : std::numeric_limits<float>::infinity();
    s.in.step = i;
    s.in.time_s = 0.05 * static_cast<double>(i);
    s.in.dt_s = 0.05;
    s.in.x_m = x(rng);
    s.in.y_m = y(rng);
    s.in.heading_rad = a(rng);
    s.in.speed_mps = v(rng);
    const float inc = static_cast<float>(2 * std::numbers::pi / beams);
    s.in.scan = {static_cast<float>(-std::numbers::pi), inc, 0.02f, 5.0f, s.ranges};
  }
  return out;
}

// The same rings along a circle of radius 4 m round the hall's centre, 1024
// steps to the round (2.5 cm a step: 0.5 m/s at 20 Hz), heading along it.
constexpr std::size_t kPathScenes = 1024;
std::vector<Scene> path_scenes(int beams) {
  std::vector<Scene> out = scenes(beams);
  out.resize(kPathScenes);
  const auto random = scenes(beams);
  for (std::size_t i = 0; i < kPathScenes; ++i) {
    Scene& s = out[i];
    s.ranges = random[i % kScenes].ranges;
    const double a = 2 * std::numbers::pi * static_cast<double>(i) / kPathScenes;
    s.in = random[i % kScenes].in;
    s.in.step = i;
    s.in.time_s = 0.05 * static_cast<double>(i);
    s.in.x_m = 6.0 + 4.0 * std::cos(a);
    s.in.y_m = 5.0 + 4.0 * std::sin(a);
    s.in.heading_rad = a + std::numbers::pi / 2;
    s.in.scan.ranges_m = s.ranges;
  }
  return out;
}

Goal goal() {
  Goal g;
  g.id = 1;
  g.x_m = 10.5;
  g.y_m = 5.0;
  g.tolerance_m = 0.3;
  g.max_speed_mps = 0.6;
  return g;
}

// The peer: the navigator's reduction, then fuzzylite for both controllers.
class FuzzylitePeer {
 public:
  FuzzylitePeer()
      : reducer_(params().scan_radius_m, fzm::geometry::deg2rad(params().velocity.obstacle_sector_deg)) {
    const NavigatorParams& p = params();
    steering_.reset(
        fl::FllImporter().fromString(fzm::fuzzy::to_fll(fzm::fuzzy::load_model(p.steering.file))));
    velocity_.reset(
        fl::FllImporter().fromString(fzm::fuzzy::to_fll(fzm::fuzzy::load_model(p.velocity.file))));
    s_d_ = steering_->getInputVariable(p.steering.distance_input);
    s_theta_ = steering_->getInputVariable(p.steering.goal_angle_input);
    s_gamma_ = steering_->getInputVariable(p.steering.obstacle_angle_input);
    s_out_ = steering_->getOutputVariable(p.steering.output);
    v_d_ = velocity_->getInputVariable(p.velocity.distance_input);
    v_g_ = velocity_->getInputVariable(p.velocity.goal_distance_input);
    v_out_ = velocity_->getOutputVariable(p.velocity.output);
    far_ = s_d_->getMaximum();
  }
  // (delta_theta, delta_v) before the navigator's limits.
  std::pair<double, double> step(const StepInput& in, const Goal& g) {
    const auto near = reducer_.reduce(in.scan);
    const double dx = g.x_m - in.x_m, dy = g.y_m - in.y_m;
    const double off = params().distance_offset_m;
    s_d_->setValue(near.all.detected ? near.all.distance_m + off : far_);
    s_theta_->setValue(goal_angle(in.heading_rad, std::atan2(dy, dx)));
    s_gamma_->setValue(near.all.detected ? near.all.angle_rad : params().no_obstacle_angle_rad);
    steering_->process();
    v_d_->setValue(near.front.detected ? near.front.distance_m + off : far_);
    v_g_->setValue(std::hypot(dx, dy));
    velocity_->process();
    return {s_out_->getValue(), v_out_->getValue() * in.dt_s};
  }

 private:
  ScanReducer reducer_;
  std::unique_ptr<fl::Engine> steering_, velocity_;
  fl::InputVariable *s_d_, *s_theta_, *s_gamma_, *v_d_, *v_g_;
  fl::OutputVariable *s_out_, *v_out_;
  double far_;
};

volatile double g_sink = 0.0;

// The timed loop: one navigator step per iteration, the scenes in turn.
void step_through(benchmark::State& state, const NavigatorParams& p, const std::vector<Scene>& all) {
  Navigator nav(p, load_controllers(p));
  nav.set_goal(goal());
  std::size_t k = 0;
  for (auto _ : state) {
    const StepOutput out = nav.step(all[k].in);
    g_sink = out.delta_heading_rad + out.delta_speed_mps;
    if (++k == all.size()) k = 0;
  }
}

void bench_fzm_with_map(benchmark::State& state) {
  const int beams = static_cast<int>(state.range(0));
  const auto all = path_scenes(beams);
  // The memory alone: never stuck, so the escape never takes over (its
  // searches are measured by plan_escape_search).
  NavigatorParams p = shipped();
  p.stuck.window_s = 1e9;
  p.stuck.halted_s = 0.0;
  step_through(state, p, all);
}

void bench_fzm(benchmark::State& state) {
  const int beams = static_cast<int>(state.range(0));
  const auto all = scenes(beams);
  step_through(state, params(), all);
}

// On a map that saw a lap of the path's scans, from a point of the path to
// the goal: an A* search on clearances already up to date (Arg 1: what a
// search costs when nothing changed since the last), or the distance
// transform of the whole window alone (Arg 0: what every search cost before
// the map was incremental, and what one costs after the window moved).
void bench_search(benchmark::State& state) {
  const auto all = path_scenes(16);
  OccupancyMemory memory(occupancy_params(shipped()));
  for (const Scene& s : all) {
    memory.follow(s.in.x_m, s.in.y_m);
    memory.insert(s.in.scan, s.in.x_m, s.in.y_m, s.in.heading_rad, shipped().footprint_radius_m);
  }
  GridPlanner planner(memory.size());
  const PlanCosts costs = plan_costs(shipped());
  const Scene& from = all.back();
  std::size_t expanded = 0;
  const bool transform_only = state.range(0) == 0;
  for (auto _ : state) {
    if (transform_only) {
      memory.invalidate_clearance();  // the whole window, every time
      memory.update_clearance();
      continue;
    }
    memory.update_clearance();  // nothing changed: nothing to do
    g_sink = static_cast<double>(planner.plan(memory, costs, from.in.x_m, from.in.y_m, 10.5, 5.0));
    expanded = planner.expanded();
  }
  state.counters["cells_expanded"] = static_cast<double>(expanded);
  state.counters["window_cells"] = static_cast<double>(memory.size()) * memory.size();
}

// A world the ring sees as a robot would: the 12 x 10 m hall's walls and 24
// posts (radius 0.15-0.4 m, seeded), 16 beams cast from the same circular
// path; readings are clearances from the 0.35 m ring, +inf beyond 5 m.
std::vector<Scene> world_scenes() {
  struct Post {
    double x, y, r;
  };
  std::vector<Post> posts;
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> x(0.8, 11.2), y(0.8, 9.2), r(0.15, 0.4);
  while (posts.size() < 24) {
    const Post q{x(rng), y(rng), r(rng)};
    if (std::abs(std::hypot(q.x - 6.0, q.y - 5.0) - 4.0) > q.r + 0.6) posts.push_back(q);  // off the path
  }
  std::vector<Scene> out = path_scenes(16);
  for (Scene& s : out) {
    for (std::size_t b = 0; b < 16; ++b) {
      const double a = s.in.scan.beam_angle_rad(b, s.in.heading_rad);
      const double dx = std::cos(a), dy = std::sin(a);
      double t = std::numeric_limits<double>::infinity();
      // Walls x = 0, 12, y = 0, 10.
      if (dx > 1e-12) t = std::min(t, (12.0 - s.in.x_m) / dx);
      if (dx < -1e-12) t = std::min(t, -s.in.x_m / dx);
      if (dy > 1e-12) t = std::min(t, (10.0 - s.in.y_m) / dy);
      if (dy < -1e-12) t = std::min(t, -s.in.y_m / dy);
      for (const Post& q : posts) {
        const double ox = s.in.x_m - q.x, oy = s.in.y_m - q.y;
        const double bq = ox * dx + oy * dy, c = ox * ox + oy * oy - q.r * q.r;
        const double disc = bq * bq - c;
        if (disc >= 0.0 && -bq - std::sqrt(disc) > 0.0) t = std::min(t, -bq - std::sqrt(disc));
      }
      const double clearance = t - 0.35;
      s.ranges[b] = clearance <= 5.0 ? static_cast<float>(std::max(clearance, 0.02))
                                     : std::numeric_limits<float>::infinity();
    }
    s.in.scan.ranges_m = s.ranges;
  }
  return out;
}

// One replan interval (replan_s 0.5 s: ten scans) of the escape's map along
// the path in the world above: ten inserts and the clearances brought up to
// date — the whole window (Arg 0, as before the map was incremental) or
// only what the scans changed (Arg 1). The peer in the same run.
void bench_replan_interval(benchmark::State& state) {
  static const auto all = world_scenes();
  const bool whole = state.range(0) == 0;
  OccupancyMemory memory(occupancy_params(shipped()));
  const double ring = shipped().footprint_radius_m;
  std::size_t k = 0;
  const auto insert = [&] {
    const Scene& s = all[k];
    memory.follow(s.in.x_m, s.in.y_m);
    memory.insert(s.in.scan, s.in.x_m, s.in.y_m, s.in.heading_rad, ring);
    k = (k + 1) % all.size();
  };
  for (std::size_t i = 0; i < all.size(); ++i) insert();  // a lap: the map has seen the world
  memory.update_clearance();
  for (auto _ : state) {
    for (int i = 0; i < 10; ++i) insert();
    if (whole) memory.invalidate_clearance();
    memory.update_clearance();
    g_sink = static_cast<double>(memory.clearances()[0]);
  }
  state.counters["window_moves"] = static_cast<double>(memory.moves());
}

void bench_fuzzylite(benchmark::State& state) {
  const int beams = static_cast<int>(state.range(0));
  const auto all = scenes(beams);
  FuzzylitePeer peer;
  const Goal g = goal();
  std::size_t k = 0;
  for (auto _ : state) {
    const auto out = peer.step(all[k].in, g);
    g_sink = out.first + out.second;
    k = (k + 1) & (kScenes - 1);
  }
}

// The two computations agree: fzm's controllers on the same reduced inputs.
double max_difference(int beams) {
  const auto all = scenes(beams);
  const NavigatorParams& p = params();
  ControllerSet c = load_controllers(p);
  ScanReducer reducer(p.scan_radius_m, fzm::geometry::deg2rad(p.velocity.obstacle_sector_deg));
  FuzzylitePeer peer;
  const Goal g = goal();
  double worst = 0.0;
  for (const Scene& s : all) {
    const auto near = reducer.reduce(s.in.scan);
    const double dx = g.x_m - s.in.x_m, dy = g.y_m - s.in.y_m;
    const double off = p.distance_offset_m;
    const double dh = c.steering.delta_heading(
        near.all.detected ? near.all.distance_m + off : 3.0, goal_angle(s.in.heading_rad, std::atan2(dy, dx)),
        near.all.detected ? near.all.angle_rad : p.no_obstacle_angle_rad);
    const double dv = c.velocity.delta_speed(near.front.detected ? near.front.distance_m + off : 3.0,
                                             std::hypot(dx, dy), 0.05);
    const auto [fh, fv] = peer.step(s.in, g);
    worst = std::max({worst, std::abs(dh - fh), std::abs(dv - fv)});
  }
  return worst;
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::RegisterBenchmark("plan_escape_search/16_beams", bench_search)
      ->Arg(1)
      ->Unit(benchmark::kNanosecond);
  benchmark::RegisterBenchmark("plan_escape_transform/16_beams", bench_search)
      ->Arg(0)
      ->Unit(benchmark::kNanosecond);
  benchmark::RegisterBenchmark("plan_escape_replan_interval/whole", bench_replan_interval)
      ->Arg(0)
      ->Unit(benchmark::kNanosecond);
  benchmark::RegisterBenchmark("plan_escape_replan_interval/incremental", bench_replan_interval)
      ->Arg(1)
      ->Unit(benchmark::kNanosecond);
  for (int beams : {16, 64}) {
    benchmark::RegisterBenchmark(("navigator_step/" + std::to_string(beams) + "_beams/fzm").c_str(),
                                 bench_fzm)
        ->Arg(beams)
        ->Unit(benchmark::kNanosecond);
    benchmark::RegisterBenchmark(("navigator_step/" + std::to_string(beams) + "_beams/fuzzylite").c_str(),
                                 bench_fuzzylite)
        ->Arg(beams)
        ->Unit(benchmark::kNanosecond);
    benchmark::RegisterBenchmark(("navigator_step/" + std::to_string(beams) + "_beams/fzm_plan_map").c_str(),
                                 bench_fzm_with_map)
        ->Arg(beams)
        ->Unit(benchmark::kNanosecond);
  }
  const auto measured = fzm::bench::run_benchmarks(argc, argv);
  if (!measured) return 1;
  const std::map<std::string, double>& ns = *measured;

  std::printf(
      "\n| navigator step, escape off: the chapter's (%zu scenes) | fzm ns/step | target | fuzzylite 6 "
      "ns/step | ratio |\n",
      kScenes);
  std::printf("|---|---:|---:|---:|---:|\n");
  int missed = 0;
  double worst = 0.0;
  for (int beams : {16, 64}) {
    const std::string base = "navigator_step/" + std::to_string(beams) + "_beams/";
    const auto f = ns.find(base + "fzm/" + std::to_string(beams));
    const auto l = ns.find(base + "fuzzylite/" + std::to_string(beams));
    if (f == ns.end() || l == ns.end()) continue;  // filtered
    const double target = beams == 16 ? 1000.0 : 3000.0;
    missed += f->second > target ? 1 : 0;
    std::printf("| %d beams | %.0f | <= %.0f (%s) | %.0f | %.1fx |\n", beams, f->second, target,
                f->second <= target ? "met" : "NOT met", l->second, l->second / f->second);
    worst = std::max(worst, max_difference(beams));
  }
  std::printf(
      "\n| with the plan escape's map (shipped), along a path | fzm ns/step | x the chapter's step |\n");
  std::printf("|---|---:|---:|\n");
  for (int beams : {16, 64}) {
    const std::string base = "navigator_step/" + std::to_string(beams) + "_beams/";
    const auto f = ns.find(base + "fzm/" + std::to_string(beams));
    const auto m = ns.find(base + "fzm_plan_map/" + std::to_string(beams));
    if (f == ns.end() || m == ns.end()) continue;
    std::printf("| %d beams | %.0f | %.1fx |\n", beams, m->second, m->second / f->second);
  }
  if (const auto s = ns.find("plan_escape_search/16_beams/1"); s != ns.end()) {
    std::printf(
        "\nthe escape's search on an unchanged map (clearances up to date + A*, every replan_s while "
        "escaping): %.0f us\n",
        s->second / 1000.0);
  }
  const auto whole = ns.find("plan_escape_replan_interval/whole/0");
  const auto incremental = ns.find("plan_escape_replan_interval/incremental/1");
  if (whole != ns.end() && incremental != ns.end()) {
    std::printf(
        "\n| one replan interval along the path in a hall of posts: 10 scans + clearances | us | x whole |\n"
        "|---|---:|---:|\n| the whole window transformed (before) | %.0f | 1.00x |\n"
        "| incremental (shipped) | %.0f | %.2fx |\n",
        whole->second / 1000.0, incremental->second / 1000.0, incremental->second / whole->second);
  }
  std::printf("\nmax |fzm - fuzzylite| over the scenes (delta_theta rad, delta_v m/s): %.3g\n", worst);
  return worst < 1e-9 && missed == 0 ? 0 : 3;
}
