// One navigator step with tracking of moving obstacles (issue 19): the
// tracker's update on the step's scan, the nearest threat (time to
// collision against the robot's own velocity) and Navigator::step, beside
// Navigator::step alone on the same scans in the same run, for a 16- and a
// 64-beam ring. Targets: <= 20 us (16 beams), <= 60 us (64 beams) CPU time.
//
// Scenes, precomputed: a 12 x 10 m room, three pillars, four cylinders
// moving at 0.4..0.8 m/s and bouncing off the walls, the robot going round
// a circle of 3 m at 0.5 m/s (20 Hz), ranges by exact ray casts. Beside
// them, a stress case: the seeded random rings of fzm-bench-navigator-step
// (each beam returning with probability 0.3 anywhere in 0.05..3 m, a new
// pattern every step), so that every step births and deletes tracks.
// Allocations per step in the timed loop are counted (operator new).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <new>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "fzm/bench/cpu_time_collector.hpp"
#include "fzm/navigator/navigator.hpp"
#include "fzm/navigator/tracker.hpp"

namespace {
std::atomic<std::uint64_t> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

namespace {

using namespace fzm::navigator;
using Eigen::Vector2d;
constexpr double kPi = std::numbers::pi;
constexpr double kDt = 0.05;
constexpr std::size_t kSteps = 1024;

struct Scene {
  StepInput in;
  std::vector<float> ranges;
};

const NavigatorParams& params() {
  static const NavigatorParams p = [] {
    NavigatorParams q = load_params(std::string(FZM_SOURCE_DIR) + "/config/navigator.yaml");
    q.escape.enabled = false;  // the chapter's step, as fzm-bench-navigator-step
    return q;
  }();
  return p;
}

// config/navigator_tracking.yaml: the navigator's own tracker and the guard
// (its memory of returns included), as fzm-navigator runs with that file.
const NavigatorParams& tracking_params() {
  static const NavigatorParams p = [] {
    NavigatorParams q = load_params(std::string(FZM_SOURCE_DIR) + "/config/navigator_tracking.yaml");
    q.escape.enabled = false;
    return q;
  }();
  return p;
}

struct Body {
  Vector2d c;
  double r;
  Vector2d v;
};

// Reflection in [lo, hi]: a triangle wave.
double bounce(double x, double lo, double hi) {
  const double span = hi - lo, m = std::fmod(x - lo, 2 * span);
  const double w = m < 0 ? m + 2 * span : m;
  return lo + (w <= span ? w : 2 * span - w);
}

double cast(const std::vector<Body>& bodies, const Vector2d& o, const Vector2d& u) {
  double best = std::numeric_limits<double>::infinity();
  for (const Body& b : bodies) {
    const Vector2d m = o - b.c;
    const double p = m.dot(u), q = m.squaredNorm() - b.r * b.r, disc = p * p - q;
    if (disc < 0) continue;
    const double s = -p - std::sqrt(disc);
    if (s >= 0) best = std::min(best, s);
  }
  // Room walls x = 0, 12, y = 0, 10 (the ray starts inside).
  for (double s : {u.x() > 0   ? (12 - o.x()) / u.x()
                   : u.x() < 0 ? -o.x() / u.x()
                               : 1e9,
                   u.y() > 0   ? (10 - o.y()) / u.y()
                   : u.y() < 0 ? -o.y() / u.y()
                               : 1e9})
    best = std::min(best, s);
  return best;
}

std::vector<Scene> room_scenes(int beams) {
  const Body movers[] = {{Vector2d(2, 2), 0.25, Vector2d(0.6, 0.3)},
                         {Vector2d(9, 8), 0.2, Vector2d(-0.4, -0.5)},
                         {Vector2d(3, 7), 0.3, Vector2d(0.7, -0.2)},
                         {Vector2d(10, 3), 0.25, Vector2d(-0.3, 0.6)}};
  const Body pillars[] = {{Vector2d(6, 5), 0.4, Vector2d::Zero()},
                          {Vector2d(2.5, 5), 0.3, Vector2d::Zero()},
                          {Vector2d(9.5, 5.5), 0.3, Vector2d::Zero()}};
  std::vector<Scene> out(kSteps);
  const double inc = 2 * kPi / beams, ring = params().footprint_radius_m;
  for (std::size_t k = 0; k < kSteps; ++k) {
    const double t = kDt * static_cast<double>(k);
    std::vector<Body> now(std::begin(pillars), std::end(pillars));
    for (const Body& m : movers)
      now.push_back(
          {Vector2d(bounce(m.c.x() + m.v.x() * t, 0.5, 11.5), bounce(m.c.y() + m.v.y() * t, 0.5, 9.5)), m.r,
           m.v});
    Scene& s = out[k];
    const double a = 0.5 * t / 3.0;  // 0.5 m/s on a 3 m circle
    s.in.step = k;
    s.in.time_s = t;
    s.in.dt_s = kDt;
    s.in.x_m = 6 + 3 * std::cos(a);
    s.in.y_m = 5 + 3 * std::sin(a);
    s.in.heading_rad = a + kPi / 2;
    s.in.speed_mps = 0.5;
    s.ranges.resize(static_cast<std::size_t>(beams));
    const Vector2d centre(s.in.x_m, s.in.y_m);
    for (int i = 0; i < beams; ++i) {
      const double b = s.in.heading_rad - kPi + i * inc;
      const Vector2d u(std::cos(b), std::sin(b));
      const double r = cast(now, centre + ring * u, u);
      s.ranges[static_cast<std::size_t>(i)] =
          r <= 5.0 ? static_cast<float>(r) : std::numeric_limits<float>::infinity();
    }
  }
  for (Scene& s : out) s.in.scan = {-kPi, 2 * kPi / beams, 0.02, 5.0, s.ranges};
  return out;
}

// fzm-bench-navigator-step's random rings, as a time sequence.
std::vector<Scene> random_scenes(int beams) {
  std::mt19937_64 rng(20261214 + static_cast<unsigned>(beams));
  std::uniform_real_distribution<double> x(0.5, 11.5), y(0.5, 9.5), a(-kPi, kPi), v(0.0, 0.6), r(0.05, 3.0),
      coin(0.0, 1.0);
  std::vector<Scene> out(kSteps);
  for (std::size_t i = 0; i < kSteps; ++i) {
    Scene& s = out[i];
    s.ranges.resize(static_cast<std::size_t>(beams));
    for (float& b : s.ranges)
      b = coin(rng) < 0.3 ? static_cast<float>(r(rng)) : std::numeric_limits<float>::infinity();
    s.in.step = i;
    s.in.time_s = kDt * static_cast<double>(i);
    s.in.dt_s = kDt;
    s.in.x_m = x(rng);
    s.in.y_m = y(rng);
    s.in.heading_rad = a(rng);
    s.in.speed_mps = v(rng);
    s.in.scan = {-kPi, 2 * kPi / beams, 0.02, 5.0, s.ranges};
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

TrackerParams tracker_params() {
  TrackerParams p;
  p.ring_radius_m = params().footprint_radius_m;
  return p;
}

volatile double g_sink = 0.0;

const std::vector<Scene>& scenes(int beams, bool random) {
  static std::map<std::pair<int, bool>, std::vector<Scene>> cache;
  auto& s = cache[{beams, random}];
  if (s.empty()) s = random ? random_scenes(beams) : room_scenes(beams);
  return s;
}

// range(0): beams; range(1): 0 step only, 1 tracker + step, 2 tracker only,
// 3 the step of the tracking file (tracker and guard inside the navigator);
// range(2): 1 random rings.
void bench(benchmark::State& state) {
  const int beams = static_cast<int>(state.range(0));
  const int mode = static_cast<int>(state.range(1));
  const auto& all = scenes(beams, state.range(2) == 1);
  const NavigatorParams& np = mode == 3 ? tracking_params() : params();
  Navigator nav(np, load_controllers(np));
  nav.set_goal(goal());
  Tracker tracker(tracker_params());
  std::size_t k = 0;
  std::uint64_t lap = 0, tracks = 0, moving = 0, steps = 0;
  const std::uint64_t allocs0 = g_allocations.load();
  for (auto _ : state) {
    const Scene& s = all[k];
    StepInput in = s.in;
    in.time_s += static_cast<double>(lap) * kDt * kSteps;  // time keeps going over laps
    double sink = 0.0;
    if (mode == 1 || mode == 2) {
      tracker.update(in.scan, in.x_m, in.y_m, in.heading_rad, in.time_s);
      const RobotMotion robot{in.x_m, in.y_m, in.speed_mps * std::cos(in.heading_rad),
                              in.speed_mps * std::sin(in.heading_rad), params().footprint_radius_m};
      const Threat t = tracker.nearest_threat(robot);
      sink += t.found ? t.time_to_collision_s + t.predicted_distance_m : 0.0;
      tracks += tracker.tracks().size();
      for (const Track& tr : tracker.tracks()) moving += tr.moving ? 1 : 0;
    }
    if (mode != 2) {
      const StepOutput out = nav.step(in);
      sink += out.delta_heading_rad + out.delta_speed_mps;
    }
    g_sink = sink;
    ++steps;
    if (++k == all.size()) {
      k = 0;
      ++lap;
      tracker.reset();  // the room's movers jump back to their start
    }
  }
  const double n = static_cast<double>(std::max<std::uint64_t>(1, steps));
  state.counters["allocs_per_step"] = static_cast<double>(g_allocations.load() - allocs0) / n;
  state.counters["tracks"] = static_cast<double>(tracks) / n;
  state.counters["moving"] = static_cast<double>(moving) / n;
}

// Over one lap of the room: how many distinct moving tracks, and the
// moving ones' mean speed (the movers go at 0.45..0.67 m/s): a check that
// the timed loop computes something real.
void check(int beams) {
  const auto& all = scenes(beams, false);
  Tracker tracker(tracker_params());
  std::vector<std::uint32_t> ids;
  double speed = 0.0;
  std::size_t samples = 0;
  for (const Scene& s : all) {
    tracker.update(s.in.scan, s.in.x_m, s.in.y_m, s.in.heading_rad, s.in.time_s);
    for (const Track& t : tracker.tracks()) {
      if (!t.moving) continue;
      if (std::find(ids.begin(), ids.end(), t.id) == ids.end()) ids.push_back(t.id);
      speed += t.velocity.norm();
      ++samples;
    }
  }
  std::printf(
      "%d beams, one lap of the room (%zu steps): %zu moving track ids, mean speed of moving tracks %.2f "
      "m/s\n",
      beams, all.size(), ids.size(), samples ? speed / static_cast<double>(samples) : 0.0);
}

}  // namespace

int main(int argc, char** argv) {
  const char* modes[] = {"step", "step_with_tracking", "tracker_only", "step_tracking_file"};
  for (int random : {0, 1}) {
    for (int beams : {16, 64}) {
      for (int mode : {0, 1, 2, 3}) {
        const std::string name = std::string("navigator_track/") + (random ? "random_rings/" : "room/") +
                                 std::to_string(beams) + "_beams/" + modes[mode];
        benchmark::RegisterBenchmark(name.c_str(), bench)
            ->Args({beams, mode, random})
            ->Unit(benchmark::kNanosecond);
      }
    }
  }
  const auto measured = fzm::bench::run_benchmarks(argc, argv);
  if (!measured) return 1;
  const std::map<std::string, double>& ns = *measured;
  int missed = 0;
  for (int random : {0, 1}) {
    std::printf(
        "\n| %s | step ns | step + tracking ns | tracker alone ns | ratio | target | step, tracking file "
        "(guard on) ns |\n",
        random ? "random rings (stress)" : "room with 4 movers");
    std::printf("|---|---:|---:|---:|---:|---:|---:|\n");
    for (int beams : {16, 64}) {
      auto get = [&](int mode) {
        const std::string key = std::string("navigator_track/") + (random ? "random_rings/" : "room/") +
                                std::to_string(beams) + "_beams/" + modes[mode] + "/" +
                                std::to_string(beams) + "/" + std::to_string(mode) + "/" +
                                std::to_string(random);
        const auto it = ns.find(key);
        return it == ns.end() ? -1.0 : it->second;
      };
      const double s = get(0), w = get(1), t = get(2), f = get(3);
      if (s < 0 || w < 0) continue;  // filtered
      const double target = beams == 16 ? 20000.0 : 60000.0;
      missed += w > target ? 1 : 0;
      std::printf("| %d beams | %.0f | %.0f | %.0f | %.1fx | <= %.0f (%s) | %.0f |\n", beams, s, w, t, w / s,
                  target, w <= target ? "met" : "NOT met", f);
    }
  }
  std::printf("\n");
  check(16);
  check(64);
  return missed == 0 ? 0 : 3;
}
