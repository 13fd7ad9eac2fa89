// fzm-nav-run: runs a scenario with the navigator driving the simulator core
// in one process (lockstep, no DDS), prints a summary, and optionally draws
// the path among the obstacles (Fig. 9 style) or writes it as CSV.
#include <cairo.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>

#include "fzm/navigator/simloop.hpp"
#include "fzm/sim/loader.hpp"

namespace {

using namespace fzm;

void draw_body(cairo_t* cr, const sim::Body& b) {
  if (b.shape.kind == sim::ShapeKind::kCylinder) {
    cairo_new_sub_path(cr);
    cairo_arc(cr, b.pose.x, b.pose.y, b.shape.radius_m, 0, 2 * 3.14159265358979);
  } else {
    const auto outline = b.shape.outline(b.pose);
    for (std::size_t i = 0; i < outline.size(); ++i) {
      if (i == 0) {
        cairo_move_to(cr, outline[i].x, outline[i].y);
      } else {
        cairo_line_to(cr, outline[i].x, outline[i].y);
      }
    }
    cairo_close_path(cr);
  }
}

void figure(const std::string& file, const sim::Scenario& scenario, const navigator::simloop::RunResult& r) {
  // World bounds from the static bodies.
  sim::Simulation world(scenario);
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (const sim::Body* b : world.model().bodies()) {
    const double e = b->shape.bounding_radius();
    x0 = std::min(x0, b->pose.x - e);
    y0 = std::min(y0, b->pose.y - e);
    x1 = std::max(x1, b->pose.x + e);
    y1 = std::max(y1, b->pose.y + e);
  }
  const double scale = 60.0;  // px per m
  const int w = static_cast<int>((x1 - x0) * scale) + 20, h = static_cast<int>((y1 - y0) * scale) + 20;
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_translate(cr, 10, h - 10);
  cairo_scale(cr, scale, -scale);
  cairo_translate(cr, -x0, -y0);
  cairo_set_line_width(cr, 0.03);
  for (const sim::Body* b : world.model().bodies()) {
    if (b->kind == sim::BodyKind::kRobot) continue;
    draw_body(cr, *b);
    if (b->kind == sim::BodyKind::kMovingObstacle) {
      cairo_set_source_rgb(cr, 0.95, 0.6, 0.2);
    } else {
      cairo_set_source_rgb(cr, 0.35, 0.35, 0.4);
    }
    cairo_fill(cr);
  }
  // Moving obstacles' scripted paths, dashed.
  const double dash[] = {0.1, 0.08};
  cairo_set_dash(cr, dash, 2, 0);
  cairo_set_source_rgb(cr, 0.95, 0.6, 0.2);
  for (const auto& m : scenario.world.moving_obstacles) {
    for (std::size_t i = 0; i < m.path.size(); ++i) {
      if (i == 0) {
        cairo_move_to(cr, m.path[i].x, m.path[i].y);
      } else {
        cairo_line_to(cr, m.path[i].x, m.path[i].y);
      }
    }
    cairo_stroke(cr);
  }
  cairo_set_dash(cr, nullptr, 0, 0);
  for (const auto& g : scenario.goals) {
    if (const auto* rg = std::get_if<sim::RobotGoal>(&g)) {
      cairo_set_source_rgb(cr, 0.1, 0.6, 0.1);
      cairo_new_sub_path(cr);
      cairo_arc(cr, rg->position.x, rg->position.y, rg->tolerance_m, 0, 2 * 3.14159265358979);
      cairo_stroke(cr);
    }
  }
  for (const auto& t : r.robots) {
    const auto* spec = scenario.world.find_robot(t.id);
    // Footprints every 2 s, then the path; escaping stretches in red.
    cairo_set_line_width(cr, 0.015);
    cairo_set_source_rgb(cr, 0.6, 0.7, 0.9);
    for (std::size_t i = 0; i < t.path.size(); i += 40) {
      cairo_new_sub_path(cr);
      cairo_arc(cr, t.path[i].x_m, t.path[i].y_m, spec ? spec->radius_m : 0.3, 0, 2 * 3.14159265358979);
      cairo_stroke(cr);
    }
    cairo_set_line_width(cr, 0.04);
    for (std::size_t i = 1; i < t.path.size(); ++i) {
      const bool esc = t.path[i].state == navigator::NavState::kEscaping;
      cairo_set_source_rgb(cr, esc ? 0.85 : 0.1, esc ? 0.1 : 0.2, esc ? 0.1 : 0.8);
      cairo_move_to(cr, t.path[i - 1].x_m, t.path[i - 1].y_m);
      cairo_line_to(cr, t.path[i].x_m, t.path[i].y_m);
      cairo_stroke(cr);
    }
  }
  cairo_destroy(cr);
  const cairo_status_t st = cairo_surface_write_to_png(surface, file.c_str());
  cairo_surface_destroy(surface);
  if (st != CAIRO_STATUS_SUCCESS) throw std::runtime_error(file + ": cannot write the PNG");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Runs a scenario with the fuzzy navigator on the simulator core, in one process (no DDS)"};
  std::string scenario_file, params_file = FZM_NAVIGATOR_DEFAULT_PARAMS, speed_mode, escape, png, csv;
  std::uint64_t steps = 0;
  app.add_option("scenario", scenario_file, "scenario file (docs/sim.md)")->required();
  app.add_option("--params", params_file, "navigator parameter file")->capture_default_str();
  app.add_option("--speed-mode", speed_mode, "steering_velocity or steering_only")
      ->check(CLI::IsMember({"steering_velocity", "steering_only"}));
  app.add_option("--escape", escape, "on or off")->check(CLI::IsMember({"on", "off"}));
  app.add_option("--steps", steps, "step limit (default: the scenario's)");
  app.add_option("--figure", png, "draw the path among the obstacles (PNG)");
  app.add_option("--csv", csv, "write the path (t, x, y, heading, speed, state)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    navigator::NavigatorParams params = navigator::load_params(params_file);
    if (!speed_mode.empty()) params.speed_mode = *navigator::parse_speed_mode(speed_mode);
    if (!escape.empty()) params.escape.enabled = escape == "on";
    const auto controllers = navigator::load_controllers(params);
    const sim::Scenario scenario = sim::load_scenario_file(scenario_file);
    const auto r = navigator::simloop::run(scenario, params, controllers, {steps, true});
    std::printf("%s (%s, escape %s): end %s, goals %s, %llu steps, %.2f s, %u collision(s)\n",
                scenario.name.c_str(), std::string(navigator::to_string(params.speed_mode)).c_str(),
                params.escape.enabled ? "on" : "off", sim::to_string(r.end), r.goals_met ? "met" : "not met",
                static_cast<unsigned long long>(r.steps), r.sim_time_s, r.collisions);
    for (const auto& t : r.robots) {
      std::printf(
          "  %s: goal %s%s, path %.2f m, min clearance %.3f m, stuck %llu steps, escaping %llu steps, %u "
          "refused\n",
          t.id.c_str(), t.goal_met ? "met at " : "not met",
          t.goal_met ? (std::to_string(t.time_to_goal_s) + " s").c_str() : "", t.path_length_m,
          t.min_clearance_m, static_cast<unsigned long long>(t.stuck_steps),
          static_cast<unsigned long long>(t.escaping_steps), t.refused_commands);
    }
    if (!png.empty()) figure(png, scenario, r);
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
