// Navigation quality, not speed: seeded cluttered rooms (random boxes and
// cylinders, random start and goal, several densities, with and without
// moving cylinders), each run in lockstep with the navigator driving the
// simulator core in this process (fzm_navigator_simloop: the same step order
// and wire types as fzm-sim, without DDS). Reports success rate, collisions,
// time to goal and path length over the reference shortest path (grid search
// with line-of-sight shortening). Target: >= 95 % success and zero
// collisions at the default density (0.10) over 200 seeds.
// --ablation: the default row with the `chapter` configuration
// (config/navigator_chapter.yaml), the chapter + each of the project's
// additions alone (its fields taken from the shipped file), and the shipped
// configuration, on the same seeds (docs/navigator.md, "Two configurations").
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "fzm/navigator/clutter.hpp"
#include "fzm/navigator/simloop.hpp"

namespace {

using namespace fzm::navigator;

struct Row {
  std::string key;  ///< for --rows
  std::string label;
  double density;
  int moving;
  std::string escape;  ///< empty: as the parameter file; else as --escape (off, on, a behaviour id)
  int seeds;
};

struct Stats {
  int runs = 0, success = 0, collided_runs = 0;
  unsigned collisions = 0, collisions_moving = 0, collisions_moving_halted = 0;
  double time_sum = 0.0, ratio_sum = 0.0, clearance_min = 1e9;
  std::vector<std::uint64_t> failed;
};

Stats run_row(const Row& row, const NavigatorParams& base, const ControllerSet& controllers,
              std::uint64_t first, bool verbose, fzm::sim::Kinematics kinematics) {
  NavigatorParams params = base;
  if (!row.escape.empty()) apply_escape_option(params, row.escape);
  clutter::RoomSpec spec;
  spec.density = row.density;
  spec.moving = row.moving;
  spec.kinematics = kinematics;
  Stats s;
  for (int i = 0; i < row.seeds; ++i) {
    const std::uint64_t seed = first + static_cast<std::uint64_t>(i);
    const clutter::Room room = clutter::make_room(spec, seed);
    const simloop::RunResult r = simloop::run(room.scenario, params, controllers, {0, false});
    const auto& t = r.robots.at(0);
    ++s.runs;
    s.collisions += r.collisions;
    s.collisions_moving += t.collisions_moving;
    s.collisions_moving_halted += t.collisions_moving_halted;
    s.collided_runs += r.collisions > 0 ? 1 : 0;
    s.clearance_min = std::min(s.clearance_min, t.min_clearance_m);
    if (r.goals_met && r.collisions == 0) {
      ++s.success;
      s.time_sum += t.time_to_goal_s;
      s.ratio_sum += t.path_length_m / room.shortest_m;
    } else {
      s.failed.push_back(seed);
    }
    if (verbose) {
      std::printf(
          "  seed %llu: %s, %u collision(s), %.1f s, min clearance %.3f m, stuck %llu, escaping %llu steps\n",
          static_cast<unsigned long long>(seed), r.goals_met ? "arrived" : "not arrived", r.collisions,
          r.goals_met ? t.time_to_goal_s : r.sim_time_s, t.min_clearance_m,
          static_cast<unsigned long long>(t.stuck_steps), static_cast<unsigned long long>(t.escaping_steps));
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
  for (const auto& [label, params] : configs) {
    // Each configuration loads its own controller files (the same files in both shipped ones).
    const ControllerSet controllers = load_controllers(params);
    const Row row{"ablation", label, 0.10, 0, "", seeds};
    const Stats s = run_row(row, params, controllers, first, verbose, kinematics);
    const double rate = 100.0 * s.success / std::max(1, s.runs);
    // No successful room: no time or path ratio to average ("—").
    char time_text[32] = "—", ratio_text[32] = "—";
    if (s.success) {
      std::snprintf(time_text, sizeof time_text, "%.1f s", s.time_sum / s.success);
      std::snprintf(ratio_text, sizeof ratio_text, "%.2f", s.ratio_sum / s.success);
    }
    std::printf("| %s | %d | %.1f %% | %u (%d) | %s | %s | %.3f m |\n", label.c_str(), s.runs, rate,
                s.collisions, s.collided_runs, time_text, ratio_text, s.clearance_min);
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
  app.add_option(
         "--rows", only,
         "run only these rows: low, default, moving, plain, wall-follow, high, high-moving (default: all)")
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
  CLI11_PARSE(app, argc, argv);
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
    clutter::RoomSpec spec;
    spec.density = figure_density;
    spec.moving = figure_moving;
    spec.kinematics = models.front();
    const clutter::Room room = clutter::make_room(spec, figure_seed);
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
      if (std::getenv("FZM_BENCH_AROUND") != nullptr) {
        for (std::size_t i = closest > 20 ? closest - 20 : 0; i < std::min(path.size(), closest + 3); ++i) {
          const auto& w = path[i];
          std::printf("  t %.2f (%.3f, %.3f) h %.3f v %.3f %s dh %.3f dv %.3f clear %.3f ring %.3f @ %.3f\n",
                      w.t_s, w.x_m, w.y_m, w.heading_rad, w.speed_mps,
                      std::string(to_string(w.state)).c_str(), w.delta_heading_rad, w.delta_speed_mps,
                      w.clearance_m, w.nearest_m, w.gamma_rad);
        }
      }
    }
    for (std::size_t i = path.size() > 5 ? path.size() - 5 : 0; i < path.size(); ++i) {
      const auto& q = path[i];
      std::printf("t %.2f (%.3f, %.3f) heading %.4f v %.3f %s dh %.4f dv %.4f d %.3f gamma %.3f theta %.3f\n",
                  q.t_s, q.x_m, q.y_m, q.heading_rad, q.speed_mps, std::string(to_string(q.state)).c_str(),
                  q.delta_heading_rad, q.delta_speed_mps, q.nearest_m, q.gamma_rad, q.theta_rad);
    }
    std::printf("seed %llu: %s, %u collision(s), shortest %.2f m, path %.2f m, %s\n",
                static_cast<unsigned long long>(figure_seed), r.goals_met ? "arrived" : "not arrived",
                r.collisions, room.shortest_m, r.robots.at(0).path_length_m, fzm::sim::to_string(r.end));
    return 0;
  }
  const std::vector<Row> rows{
      {"low", "low (0.05), static", 0.05, 0, "", other_seeds},
      {"default", "**default (0.10), static**", 0.10, 0, "", seeds},
      {"moving", "default (0.10), 2 moving", 0.10, 2, "", seeds},
      {"plain", "default (0.10), static, escape off (shipped seek, no escape)", 0.10, 0, "off", other_seeds},
      {"wall-follow", "default (0.10), static, escape wall_follow (boundary following)", 0.10, 0,
       "wall_follow", seeds},
      {"high", "high (0.15), static", 0.15, 0, "", other_seeds},
      {"high-moving", "high (0.15), 2 moving", 0.15, 2, "", other_seeds},
  };
  std::printf(
      "| robot | density, obstacles | seeds | success | collisions (runs) | mean time to goal | "
      "path / shortest | min clearance |\n|---|---|---:|---:|---:|---:|---:|---:|\n");
  // The target is the shipped robot's (omni); the unicycle's default row is
  // judged only when it is the one run.
  bool target = true, measured = false;
  std::vector<std::pair<std::string, std::vector<std::uint64_t>>> failures;
  std::vector<std::string> attribution;
  for (const fzm::sim::Kinematics model : models) {
    const std::string robot = fzm::sim::to_string(model);
    for (const Row& row : rows) {
      if (!only.empty() && std::find(only.begin(), only.end(), row.key) == only.end()) continue;
      const Stats s = run_row(row, params, controllers, first, verbose, model);
      const double rate = 100.0 * s.success / std::max(1, s.runs);
      std::printf("| %s | %s | %d | %.1f %% | %u (%d) | %.1f s | %.2f | %.3f m |\n", robot.c_str(),
                  row.label.c_str(), s.runs, rate, s.collisions, s.collided_runs,
                  s.success ? s.time_sum / s.success : 0.0, s.success ? s.ratio_sum / s.success : 0.0,
                  s.clearance_min);
      std::fflush(stdout);
      if (row.key == "default" && model == models.front()) {
        measured = true;
        target = rate >= 95.0 && s.collisions == 0;
      }
      failures.emplace_back(robot + ", " + row.label, s.failed);
      if (s.collisions_moving > 0) {
        attribution.push_back(robot + ", " + row.label + ": " + std::to_string(s.collisions_moving) + " of " +
                              std::to_string(s.collisions) + " collision(s) with a moving obstacle, " +
                              std::to_string(s.collisions_moving_halted) + " of them with the robot halted");
      }
    }
  }
  std::printf("\ntarget (%s robot, default density, static: >= 95 %% success, 0 collisions): %s\n",
              fzm::sim::to_string(models.front()),
              !measured ? "not measured (row not run)"
              : target  ? "met"
                        : "NOT met");
  for (const auto& a : attribution) std::printf("%s\n", a.c_str());
  for (const auto& [label, seeds_failed] : failures) {
    if (seeds_failed.empty()) continue;
    std::printf("failed seeds, %s:", label.c_str());
    for (auto s : seeds_failed) std::printf(" %llu", static_cast<unsigned long long>(s));
    std::printf("\n");
  }
  return target ? 0 : 3;
}
