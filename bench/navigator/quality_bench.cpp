// Navigation quality, not speed: seeded cluttered rooms (random boxes and
// cylinders, random start and goal, several densities), with and without
// moving obstacles of three kinds (scripted cylinders, social-force
// pedestrians, distracted walkers that do not see the robot), a doorway a
// walker stands in, and a dense hall of small sharp obstacles whose goals
// may be unreachable; each run in lockstep with the navigator driving the
// simulator core in this process (fzm_navigator_simloop: the same step
// order and wire types as fzm-sim, without DDS). Reports success, each
// collision class (collision_class.hpp), time to goal and path length over
// the reference shortest path (grid search with line-of-sight shortening).
// Targets: docs/navigator.md, "Navigation quality".
// --ablation: the default row with the `chapter` configuration
// (config/navigator_chapter.yaml), the chapter + each of the project's
// additions alone (its fields taken from the shipped file), and the shipped
// configuration, on the same seeds (docs/navigator.md, "Two configurations").
// On a terminal, standard error shows a condensed progress line (rooms run
// of all, elapsed, ETA, the row: fzm/app/progress.hpp); in a log or a pipe it
// shows nothing, and standard output is the same either way.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "fzm/app/progress.hpp"
#include "fzm/navigator/clutter.hpp"
#include "fzm/navigator/simloop.hpp"

namespace {

using namespace fzm::navigator;

enum class WorldKind { kRoom, kDoorway, kHall };

struct Row {
  std::string key;  ///< for --rows
  std::string label;
  WorldKind world = WorldKind::kRoom;
  double density = 0.10;
  int moving = 0;
  fzm::sim::MoverBehavior movers = fzm::sim::MoverBehavior::kScripted;
  std::string escape;  ///< empty: as the parameter file; else as --escape (off, on, a behaviour id)
  int seeds = 0;
  double target_success = -1.0;  ///< percent; < 0: no target for this row
};

struct Stats {
  int runs = 0, success = 0, arrived = 0, at_fault_runs = 0, unreachable = 0;
  unsigned collisions = 0, at_fault = 0, not_at_fault = 0, unavoidable = 0;
  double time_sum = 0.0, ratio_sum = 0.0, clearance_min = 1e9;
  std::vector<std::uint64_t> failed;       ///< reachable rooms not succeeded
  std::vector<std::uint64_t> at_fault_in;  ///< rooms with an at-fault collision
  /// The tracker against ground truth (simloop.hpp), when tracking is on.
  std::uint64_t steps = 0, phantom_steps = 0, mover_near_steps = 0, mover_tracked_steps = 0;
  int phantom_rooms = 0;
};

clutter::Room make(const Row& row, std::uint64_t seed, fzm::sim::Kinematics kinematics) {
  if (row.world == WorldKind::kHall) {
    clutter::HallSpec spec;
    spec.kinematics = kinematics;
    return clutter::make_hall(spec, seed);
  }
  clutter::RoomSpec spec;
  spec.density = row.density;
  spec.moving = row.moving;
  spec.mover_behavior = row.movers;
  spec.doorway = row.world == WorldKind::kDoorway;
  spec.kinematics = kinematics;
  return clutter::make_room(spec, seed);
}

// The rooms run of all rooms this invocation runs, on the progress line.
// clear() before anything is printed, so a line of output never starts
// behind it (stdout and stderr on the same terminal).
struct Progress {
  fzm::app::ProgressLine line{"fzm-bench-navigator-quality"};
  std::uint64_t done = 0;
  std::uint64_t total = 0;
  void room(const std::string& detail) { line.update(++done, total, detail); }
  void clear() { line.clear(); }
};

// Success: the goal reached in time with no at-fault collision (a robot
// rammed while standing still, or hit where no escape existed, has done
// nothing wrong; those collisions are counted in their own columns).
Stats run_row(const Row& row, const NavigatorParams& base, const ControllerSet& controllers,
              std::uint64_t first, bool verbose, fzm::sim::Kinematics kinematics, Progress& progress,
              const std::string& what) {
  NavigatorParams params = base;
  if (!row.escape.empty()) apply_escape_option(params, row.escape);
  Stats s;
  for (int i = 0; i < row.seeds; ++i) {
    const std::uint64_t seed = first + static_cast<std::uint64_t>(i);
    const clutter::Room room = make(row, seed, kinematics);
    const simloop::RunResult r = simloop::run(room.scenario, params, controllers, {0, false});
    progress.room(what);
    const auto& t = r.robots.at(0);
    ++s.runs;
    s.collisions += r.collisions;
    s.at_fault += t.collisions_at_fault;
    s.not_at_fault += t.collisions_not_at_fault;
    s.unavoidable += t.collisions_unavoidable;
    s.at_fault_runs += t.collisions_at_fault > 0 ? 1 : 0;
    if (t.collisions_at_fault > 0) s.at_fault_in.push_back(seed);
    s.clearance_min = std::min(s.clearance_min, t.min_clearance_m);
    s.steps += r.steps;
    s.phantom_steps += t.phantom_steps;
    s.phantom_rooms += t.phantom_steps > 0 ? 1 : 0;
    s.mover_near_steps += t.mover_near_steps;
    s.mover_tracked_steps += t.mover_tracked_steps;
    s.arrived += r.goals_met ? 1 : 0;
    if (!room.reachable) {
      ++s.unreachable;
    } else if (r.goals_met && t.collisions_at_fault == 0) {
      ++s.success;
      s.time_sum += t.time_to_goal_s;
      s.ratio_sum += t.path_length_m / room.shortest_m;
    } else {
      s.failed.push_back(seed);
    }
    if (verbose) {
      progress.clear();
      std::printf(
          "  seed %llu: %s%s, %u collision(s) (%u at fault, %u not, %u unavoidable), %.1f s, min clearance "
          "%.3f "
          "m, stuck %llu, escaping %llu, phantom mover %llu steps, mover near %llu tracked %llu steps\n",
          static_cast<unsigned long long>(seed), r.goals_met ? "arrived" : "not arrived",
          room.reachable ? "" : " (unreachable)", r.collisions, t.collisions_at_fault,
          t.collisions_not_at_fault, t.collisions_unavoidable, r.goals_met ? t.time_to_goal_s : r.sim_time_s,
          t.min_clearance_m, static_cast<unsigned long long>(t.stuck_steps),
          static_cast<unsigned long long>(t.escaping_steps), static_cast<unsigned long long>(t.phantom_steps),
          static_cast<unsigned long long>(t.mover_near_steps),
          static_cast<unsigned long long>(t.mover_tracked_steps));
    }
  }
  return s;
}

// One of the project's additions to the chapter's navigator: its fields
// copied from `from` (the shipped parameters) into `to` (the chapter's).
struct Addition {
  std::string name;
  void (*apply)(NavigatorParams& to, const NavigatorParams& from);
};

const std::vector<Addition>& additions() {
  static const std::vector<Addition> list{
      {"distance offset (`distance_offset_m`)",
       [](NavigatorParams& to, const NavigatorParams& from) {
         to.distance_offset_m = from.distance_offset_m;
       }},
      {"turn commitment (`commit`)",
       [](NavigatorParams& to, const NavigatorParams& from) { to.commit = from.commit; }},
      {"frontal sector for the velocity input (`velocity.obstacle_sector_deg`)",
       [](NavigatorParams& to, const NavigatorParams& from) {
         to.velocity.obstacle_sector_deg = from.velocity.obstacle_sector_deg;
       }},
      {"creep (`creep_speed_mps`, `creep_clearance_m`)",
       [](NavigatorParams& to, const NavigatorParams& from) {
         to.creep_speed_mps = from.creep_speed_mps;
         to.creep_clearance_m = from.creep_clearance_m;
       }},
      {"escape (`escape`, `behaviors.escape`)",
       [](NavigatorParams& to, const NavigatorParams& from) { to.escape = from.escape; }},
  };
  return list;
}

// Prints one table row per configuration; returns 0.
int run_ablation(const NavigatorParams& shipped, const NavigatorParams& chapter, int seeds,
                 std::uint64_t first, bool verbose, fzm::sim::Kinematics kinematics) {
  std::printf("robot: %s\n", fzm::sim::to_string(kinematics));
  std::vector<std::pair<std::string, NavigatorParams>> configs{{"`chapter`", chapter}};
  for (const Addition& a : additions()) {
    NavigatorParams p = chapter;
    a.apply(p, shipped);
    configs.emplace_back("`chapter` + " + a.name, p);
  }
  configs.emplace_back("`shipped`", shipped);
  std::printf(
      "| configuration (default density 0.10, static) | seeds | success | collisions (runs) | mean time to "
      "goal | "
      "path / shortest | min clearance |\n|---|---:|---:|---:|---:|---:|---:|\n");
  std::vector<std::pair<std::string, std::vector<std::uint64_t>>> failures;
  Progress progress;
  progress.total = static_cast<std::uint64_t>(std::max(0, seeds)) * configs.size();
  std::size_t index = 0;
  for (const auto& [label, params] : configs) {
    // Each configuration loads its own controller files (the same files in both shipped ones).
    const ControllerSet controllers = load_controllers(params);
    Row row;
    row.key = "ablation";
    row.label = label;
    row.seeds = seeds;
    const Stats s =
        run_row(row, params, controllers, first, verbose, kinematics, progress,
                "configuration " + std::to_string(++index) + "/" + std::to_string(configs.size()));
    progress.clear();
    const double rate = 100.0 * s.success / std::max(1, s.runs);
    // No successful room: no time or path ratio to average ("—").
    char time_text[32] = "—", ratio_text[32] = "—";
    if (s.success) {
      std::snprintf(time_text, sizeof time_text, "%.1f s", s.time_sum / s.success);
      std::snprintf(ratio_text, sizeof ratio_text, "%.2f", s.ratio_sum / s.success);
    }
    std::printf("| %s | %d | %.1f %% | %u (%d) | %s | %s | %.3f m |\n", label.c_str(), s.runs, rate,
                s.collisions, s.at_fault_runs, time_text, ratio_text, s.clearance_min);
    std::fflush(stdout);
    failures.emplace_back(label, s.failed);
  }
  for (const auto& [label, seeds_failed] : failures) {
    std::printf("failed seeds, %s (%zu):", label.c_str(), seeds_failed.size());
    for (auto s : seeds_failed) std::printf(" %llu", static_cast<unsigned long long>(s));
    std::printf("\n");
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Navigation quality of fzm-navigator over seeded cluttered rooms (in-process lockstep)"};
  std::string params_file = std::string(FZM_SOURCE_DIR) + "/config/navigator.yaml";
  int seeds = 200;
  int other_seeds = 50;
  std::uint64_t first = 1;
  app.add_option("--params", params_file, "navigator parameter file (the `shipped` configuration)")
      ->capture_default_str();
  std::string chapter_file = std::string(FZM_SOURCE_DIR) + "/config/navigator_chapter.yaml";
  bool ablation = false;
  auto* ablation_flag = app.add_flag(
      "--ablation", ablation,
      "instead of the rows: the default row (--seeds) with the chapter configuration, the chapter + each "
      "addition alone (taken from --params), and --params");
  app.add_option("--chapter-params", chapter_file, "with --ablation: the `chapter` configuration")
      ->capture_default_str();
  app.add_option("--seeds", seeds, "seeds for the default-density rows")->capture_default_str();
  app.add_option("--other-seeds", other_seeds, "seeds for the other rows")->capture_default_str();
  app.add_option("--first-seed", first, "first seed")->capture_default_str();
  std::vector<std::string> only;
  app.add_option("--rows", only,
                 "run only these rows: low, default, moving, pedestrians, distracted, doorway, plain, "
                 "wall-follow, high, "
                 "high-moving, high-pedestrians, high-distracted, hall (default: all)")
      ->check(CLI::IsMember({"low", "default", "moving", "pedestrians", "distracted", "doorway", "plain",
                             "wall-follow", "high", "high-moving", "high-pedestrians", "high-distracted",
                             "hall"}))
      ->excludes(ablation_flag);
  bool verbose = false;
  app.add_flag("--verbose", verbose, "one line per room");
  std::string kinematics_text = "both";
  app.add_option(
         "--kinematics", kinematics_text,
         "the robot's drive: omni (the shipped Robuter, 1.0 m/s^2), unicycle (0.5 m/s^2, 90 deg/s: the "
         "model before issue 18) or both (each row for each; --figure and --ablation: the first, omni)")
      ->check(CLI::IsMember({"omni", "unicycle", "both"}))
      ->capture_default_str();
  std::string escape;
  app.add_option("--escape", escape, std::string(kEscapeOptionHelp) + ", for every row")
      ->excludes(ablation_flag);
  std::uint64_t figure_seed = 0;
  std::string figure_file;
  double figure_density = 0.10;
  int figure_moving = 0;
  auto* fig = app.add_option("--figure", figure_file,
                             "draw one room's run (with --seed, --density, --moving) and exit");
  fig->excludes(ablation_flag);
  app.add_option("--seed", figure_seed, "the room to draw")->needs(fig);
  app.add_option("--density", figure_density, "its density")->needs(fig);
  app.add_option("--moving", figure_moving, "its moving obstacles")->needs(fig);
  std::string figure_row;
  app.add_option("--row", figure_row, "instead of --density and --moving: a room of this row (see --rows)")
      ->needs(fig);
  int hall_seeds = 30;
  app.add_option("--hall-seeds", hall_seeds, "seeds for the dense hall")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  using fzm::sim::MoverBehavior;
  const MoverBehavior kScripted = MoverBehavior::kScripted, kWalker = MoverBehavior::kPedestrian,
                      kDistracted = MoverBehavior::kDistracted;
  // Targets (issue 19): 95 % at the default density, 90 % at the high one,
  // and no at-fault collision anywhere (the static default row: none at all).
  const std::vector<Row> rows{
      {"low", "low (0.05), static", WorldKind::kRoom, 0.05, 0, kScripted, "", other_seeds, -1},
      {"default", "**default (0.10), static**", WorldKind::kRoom, 0.10, 0, kScripted, "", seeds, 95},
      {"moving", "default (0.10), 2 scripted", WorldKind::kRoom, 0.10, 2, kScripted, "", seeds, 95},
      {"pedestrians", "default (0.10), 2 pedestrians", WorldKind::kRoom, 0.10, 2, kWalker, "", seeds, 95},
      {"distracted", "default (0.10), 2 distracted walkers", WorldKind::kRoom, 0.10, 2, kDistracted, "",
       seeds, 95},
      {"doorway", "default (0.10), a walker standing in the door", WorldKind::kDoorway, 0.10, 1, kScripted,
       "", seeds, 95},
      {"plain", "default (0.10), static, escape off (shipped seek, no escape)", WorldKind::kRoom, 0.10, 0,
       kScripted, "off", other_seeds, -1},
      {"wall-follow", "default (0.10), static, escape wall_follow (boundary following)", WorldKind::kRoom,
       0.10, 0, kScripted, "wall_follow", seeds, -1},
      {"high", "high (0.15), static", WorldKind::kRoom, 0.15, 0, kScripted, "", other_seeds, 90},
      {"high-moving", "high (0.15), 2 scripted", WorldKind::kRoom, 0.15, 2, kScripted, "", other_seeds, 90},
      {"high-pedestrians", "high (0.15), 2 pedestrians", WorldKind::kRoom, 0.15, 2, kWalker, "", other_seeds,
       90},
      {"high-distracted", "high (0.15), 2 distracted walkers", WorldKind::kRoom, 0.15, 2, kDistracted, "",
       other_seeds, 90},
      {"hall", "dense hall 14 x 10 m, 40 small sharp obstacles", WorldKind::kHall, 0.0, 0, kScripted, "",
       hall_seeds, -1},
  };
  std::vector<fzm::sim::Kinematics> models;
  if (kinematics_text != "unicycle") models.push_back(fzm::sim::Kinematics::kOmni);
  if (kinematics_text != "omni") models.push_back(fzm::sim::Kinematics::kUnicycle);
  NavigatorParams params = load_params(params_file);
  if (!escape.empty()) apply_escape_option(params, escape);
  if (ablation) {
    return run_ablation(params, load_params(chapter_file), seeds, first, verbose, models.front());
  }
  const ControllerSet controllers = load_controllers(params);
  if (!figure_file.empty()) {
    Row row;
    row.density = figure_density;
    row.moving = figure_moving;
    if (!figure_row.empty()) {
      const auto it =
          std::find_if(rows.begin(), rows.end(), [&](const Row& r) { return r.key == figure_row; });
      if (it == rows.end()) {
        std::fprintf(stderr, "--row: no row '%s' (see --help)\n", figure_row.c_str());
        return 2;
      }
      row = *it;
    }
    if (!row.escape.empty()) apply_escape_option(params, row.escape);
    const clutter::Room room = make(row, figure_seed, models.front());
    const simloop::RunResult r = simloop::run(room.scenario, params, controllers);
    simloop::draw_figure(figure_file, room.scenario, r);
    const auto& path = r.robots.at(0).path;
    // State changes, then the last steps.
    for (std::size_t i = 0; i < path.size(); ++i) {
      if (i == 0 || path[i].state != path[i - 1].state) {
        std::printf("t %.2f (%.2f, %.2f) -> %s\n", path[i].t_s, path[i].x_m, path[i].y_m,
                    std::string(to_string(path[i].state)).c_str());
      }
    }
    // The closest the robot came to anything (ground truth), and what its
    // ring read then.
    std::size_t closest = 0;
    for (std::size_t i = 0; i < path.size(); ++i) {
      if (path[i].clearance_m < path[closest].clearance_m) closest = i;
    }
    if (!path.empty()) {
      const auto& q = path[closest];
      std::printf(
          "closest: t %.2f (%.3f, %.3f) heading %.4f v %.3f %s clearance %.3f m, ring's nearest %.3f m "
          "at gamma %.3f\n",
          q.t_s, q.x_m, q.y_m, q.heading_rad, q.speed_mps, std::string(to_string(q.state)).c_str(),
          q.clearance_m, q.nearest_m, q.gamma_rad);
      if (const char* around = std::getenv("FZM_BENCH_AROUND"); around != nullptr) {
        // FZM_BENCH_AROUND=N: the N steps before the first at-fault
        // collision, or without one the closest, or FZM_BENCH_AT; 1 (the
        // old on-switch) or not a number: 20.
        const unsigned long n = std::strtoul(around, nullptr, 10);
        const std::size_t before = n > 1 ? n : 20;
        std::size_t centre = closest;
        const auto& log = r.robots.at(0).collision_log;
        const auto fault =
            std::find_if(log.begin(), log.end(), [](const auto& c) { return c.cls == "at fault"; });
        if (const char* at_text = std::getenv("FZM_BENCH_AT"); at_text != nullptr) {
          // FZM_BENCH_AT=T: the steps before simulated time T instead.
          const double t = std::strtod(at_text, nullptr);
          const auto at =
              std::find_if(path.begin(), path.end(), [&](const auto& w) { return w.t_s >= t - 1e-9; });
          centre = at != path.end() ? static_cast<std::size_t>(at - path.begin()) : path.size() - 1;
          std::printf("steps before t %.2f:\n", t);
        } else if (fault != log.end()) {
          const auto at = std::find_if(path.begin(), path.end(),
                                       [&](const auto& w) { return w.t_s >= fault->t_s - 1e-9; });
          if (at != path.end()) centre = static_cast<std::size_t>(at - path.begin());
          std::printf("steps before the first at-fault collision (t %.2f):\n", fault->t_s);
        }
        for (std::size_t i = centre > before ? centre - before : 0; i < std::min(path.size(), centre + 3);
             ++i) {
          const auto& w = path[i];
          // The nearest moving obstacle's centre (ground truth), if any.
          char truth[64] = "";
          double best = std::numeric_limits<double>::infinity();
          for (const auto& mover : r.mover_paths) {
            if (i >= mover.size()) continue;
            const double d = std::hypot(mover[i].x - w.x_m, mover[i].y - w.y_m);
            if (d < best) {
              best = d;
              std::snprintf(truth, sizeof truth, " nearest mover at (%.2f, %.2f)", mover[i].x, mover[i].y);
            }
          }
          std::printf(
              "  t %.2f (%.3f, %.3f) h %.3f v %.3f %s dh %.3f dv %.3f clear %.3f ring %.3f @ %.3f mover "
              "%.3f approach %.3f%s%s\n",
              w.t_s, w.x_m, w.y_m, w.heading_rad, w.speed_mps, std::string(to_string(w.state)).c_str(),
              w.delta_heading_rad, w.delta_speed_mps, w.clearance_m, w.nearest_m, w.gamma_rad, w.threat_m,
              w.approach_m, w.guarded ? " guarded" : "", truth);
        }
      }
    }
    for (std::size_t i = path.size() > 5 ? path.size() - 5 : 0; i < path.size(); ++i) {
      const auto& q = path[i];
      std::printf("t %.2f (%.3f, %.3f) heading %.4f v %.3f %s dh %.4f dv %.4f d %.3f gamma %.3f theta %.3f\n",
                  q.t_s, q.x_m, q.y_m, q.heading_rad, q.speed_mps, std::string(to_string(q.state)).c_str(),
                  q.delta_heading_rad, q.delta_speed_mps, q.nearest_m, q.gamma_rad, q.theta_rad);
    }
    for (const auto& c : r.robots.at(0).collision_log) {
      std::printf("collision: t %.2f with %s, %s, robot closing at %.3f m/s\n", c.t_s, c.body.c_str(),
                  c.cls.c_str(), c.closing_mps);
    }
    std::printf("seed %llu: %s, %u collision(s), shortest %.2f m, path %.2f m, %s\n",
                static_cast<unsigned long long>(figure_seed), r.goals_met ? "arrived" : "not arrived",
                r.collisions, room.shortest_m, r.robots.at(0).path_length_m, fzm::sim::to_string(r.end));
    return 0;
  }
  std::printf(
      "| robot | world, obstacles | seeds | success | at-fault collisions (runs) | not at fault | "
      "unavoidable | "
      "unreachable | mean time to goal | path / shortest | min clearance |\n"
      "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  // The targets are the shipped robot's (omni); the unicycle's rows are
  // judged only when it is the one run.
  std::vector<std::string> missed;
  int judged = 0;
  std::vector<std::pair<std::string, Stats>> results;
  const auto selected = [&only](const Row& row) {
    return only.empty() || std::find(only.begin(), only.end(), row.key) != only.end();
  };
  Progress progress;
  std::size_t row_count = 0, row_index = 0;
  for (const Row& row : rows) {
    if (!selected(row)) continue;
    progress.total += static_cast<std::uint64_t>(std::max(0, row.seeds)) * models.size();
    row_count += models.size();
  }
  for (const fzm::sim::Kinematics model : models) {
    const std::string robot = fzm::sim::to_string(model);
    for (const Row& row : rows) {
      if (!selected(row)) continue;
      const Stats s = run_row(row, params, controllers, first, verbose, model, progress,
                              "row " + std::to_string(++row_index) + "/" + std::to_string(row_count) + " " +
                                  row.key + ", " + robot);
      progress.clear();
      const int reachable = s.runs - s.unreachable;
      const double rate = 100.0 * s.success / std::max(1, reachable);
      char time_text[32] = "—", ratio_text[32] = "—";
      if (s.success) {
        std::snprintf(time_text, sizeof time_text, "%.1f s", s.time_sum / s.success);
        std::snprintf(ratio_text, sizeof ratio_text, "%.2f", s.ratio_sum / s.success);
      }
      std::printf("| %s | %s | %d | %.1f %% | %u (%d) | %u | %u | %d | %s | %s | %.3f m |\n", robot.c_str(),
                  row.label.c_str(), s.runs, rate, s.at_fault, s.at_fault_runs, s.not_at_fault, s.unavoidable,
                  s.unreachable, time_text, ratio_text, s.clearance_min);
      std::fflush(stdout);
      if (model == models.front() && row.escape.empty()) {  // the reference configurations are not judged
        ++judged;
        const bool rate_ok = row.target_success < 0.0 || rate >= row.target_success;
        const bool faults_ok = row.key == "default" ? s.collisions == 0 : s.at_fault == 0;
        if (!rate_ok || !faults_ok) {
          char target_text[32] = "none";
          if (row.target_success >= 0.0)
            std::snprintf(target_text, sizeof target_text, "%.0f %%", row.target_success);
          char why[200];
          std::snprintf(why, sizeof why, "%s: %.1f %% (target %s), %u at-fault collision(s)",
                        row.label.c_str(), rate, target_text, s.at_fault);
          missed.emplace_back(why);
        }
      }
      results.emplace_back(robot + ", " + row.label, s);
    }
  }
  std::printf(
      "\ntargets (%s robot: success >= 95 %% at the default density, >= 90 %% at the high one, of the "
      "reachable rooms; no at-fault collision in any row, no collision at all in the static default row): "
      "%s\n",
      fzm::sim::to_string(models.front()),
      judged == 0      ? "not measured (no row run)"
      : missed.empty() ? "met"
                       : "NOT met");
  for (const auto& m : missed) std::printf("  missed: %s\n", m.c_str());
  for (const auto& [label, s] : results) {
    if (!s.failed.empty()) {
      std::printf("failed seeds (navigator), %s:", label.c_str());
      for (auto seed : s.failed) std::printf(" %llu", static_cast<unsigned long long>(seed));
      std::printf("\n");
    }
    if (!s.at_fault_in.empty()) {
      std::printf("at-fault collisions in seeds, %s:", label.c_str());
      for (auto seed : s.at_fault_in) std::printf(" %llu", static_cast<unsigned long long>(seed));
      std::printf("\n");
    }
  }
  if (params.tracking.enabled) {
    // What the tracker called moving, against where the movers were: the
    // false movers the robot reacted to, and how much of the motion near it
    // it saw.
    for (const auto& [label, s] : results) {
      std::printf(
          "tracker, %s: a phantom mover (> %.1f m from every mover) in %llu of %llu steps (%.1f %%, %d "
          "rooms)",
          label.c_str(), simloop::kPhantomDistanceM, static_cast<unsigned long long>(s.phantom_steps),
          static_cast<unsigned long long>(s.steps),
          100.0 * static_cast<double>(s.phantom_steps) /
              static_cast<double>(std::max<std::uint64_t>(1, s.steps)),
          s.phantom_rooms);
      if (s.mover_near_steps > 0)
        std::printf(
            "; a mover within %.1f m tracked moving in %llu of %llu steps (%.1f %%)", simloop::kNearMoverM,
            static_cast<unsigned long long>(s.mover_tracked_steps),
            static_cast<unsigned long long>(s.mover_near_steps),
            100.0 * static_cast<double>(s.mover_tracked_steps) / static_cast<double>(s.mover_near_steps));
      std::printf("\n");
    }
  }
  const bool target = judged > 0 && missed.empty();
  return target ? 0 : 3;
}
