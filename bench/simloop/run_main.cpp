// fzm-nav-run: runs a scenario with the navigator driving the simulator core
// in one process (lockstep, no DDS), prints a summary, and optionally draws
// the path among the obstacles (Fig. 9 style) or writes it as CSV.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>

#include "fzm/navigator/simloop.hpp"
#include "fzm/sim/loader.hpp"

namespace {
using namespace fzm;
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Runs a scenario with the fuzzy navigator on the simulator core, in one process (no DDS)"};
  std::string scenario_file, params_file = FZM_NAVIGATOR_DEFAULT_PARAMS, speed_mode, escape, png, csv;
  std::uint64_t steps = 0;
  app.add_option("scenario", scenario_file, "scenario file (docs/sim.md)")->required();
  app.add_option("--params", params_file, "navigator parameter file")->capture_default_str();
  app.add_option("--speed-mode", speed_mode, "steering_velocity or steering_only")
      ->check(CLI::IsMember({"steering_velocity", "steering_only"}));
  app.add_option("--escape", escape, navigator::kEscapeOptionHelp);
  app.add_option("--steps", steps, "step limit (default: the scenario's)");
  app.add_option("--figure", png, "draw the path among the obstacles (PNG)");
  app.add_option("--csv", csv, "write the path (t, x, y, heading, speed, state)");
  CLI11_PARSE(app, argc, argv);
  try {
    navigator::NavigatorParams params = navigator::load_params(params_file);
    if (!speed_mode.empty()) params.speed_mode = *navigator::parse_speed_mode(speed_mode);
    if (!escape.empty()) navigator::apply_escape_option(params, escape);
    const auto controllers = navigator::load_controllers(params);
    const sim::Scenario scenario = sim::load_scenario_file(scenario_file);
    const auto r = navigator::simloop::run(scenario, params, controllers, {steps, true});
    std::printf("%s (%s, escape %s): end %s, goals %s, %llu steps, %.2f s, %u collision(s)\n",
                scenario.name.c_str(), std::string(navigator::to_string(params.speed_mode)).c_str(),
                params.escape.enabled ? params.escape.behavior.c_str() : "off", sim::to_string(r.end),
                r.goals_met ? "met" : "not met", static_cast<unsigned long long>(r.steps), r.sim_time_s,
                r.collisions);
    for (const auto& t : r.robots) {
      std::printf(
          "  %s: goal %s%s, path %.2f m, min clearance %.3f m, stuck %llu steps, escaping %llu steps, %u "
          "refused\n",
          t.id.c_str(), t.goal_met ? "met at " : "not met",
          t.goal_met ? (std::to_string(t.time_to_goal_s) + " s").c_str() : "", t.path_length_m,
          t.min_clearance_m, static_cast<unsigned long long>(t.stuck_steps),
          static_cast<unsigned long long>(t.escaping_steps), t.refused_commands);
    }
    if (!png.empty()) navigator::simloop::draw_figure(png, scenario, r);
    if (!csv.empty()) {
      std::ofstream out(csv);
      out << "robot,t_s,x_m,y_m,heading_rad,speed_mps,state,delta_heading_rad,delta_speed_mps,nearest_m,"
             "gamma_rad,"
             "theta_rad\n";
      for (const auto& t : r.robots) {
        for (const auto& s : t.path) {
          out << t.id << ',' << s.t_s << ',' << s.x_m << ',' << s.y_m << ',' << s.heading_rad << ','
              << s.speed_mps << ',' << navigator::to_string(s.state) << ',' << s.delta_heading_rad << ','
              << s.delta_speed_mps << ',' << s.nearest_m << ',' << s.gamma_rad << ',' << s.theta_rad << '\n';
        }
      }
      if (!out) throw std::runtime_error(csv + ": cannot write");
    }
    return r.goals_met && r.collisions == 0 ? 0 : 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fzm-nav-run: %s\n", e.what());
    return 2;
  }
}
