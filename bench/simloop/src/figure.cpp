// Fig. 9-style drawings of runs: obstacles, moving obstacles' paths, the
// goal, footprints every 2 s and the path (red where escaping). Cairo.
#include <cairo.h>

#include <stdexcept>

#include "fzm/navigator/simloop.hpp"

namespace fzm::navigator::simloop {

namespace {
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

}  // namespace

void draw_figure(const std::string& file, const sim::Scenario& scenario, const RunResult& r) {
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
  // Walkers' tracks as they walked them (their motion depends on the run).
  cairo_set_line_width(cr, 0.02);
  for (std::size_t j = 0; j < r.mover_paths.size() && j < scenario.world.moving_obstacles.size(); ++j) {
    if (scenario.world.moving_obstacles[j].behavior == sim::MoverBehavior::kScripted) continue;
    const auto& track = r.mover_paths[j];
    for (std::size_t i = 0; i < track.size(); ++i) {
      if (i == 0) {
        cairo_move_to(cr, track[i].x, track[i].y);
      } else {
        cairo_line_to(cr, track[i].x, track[i].y);
      }
    }
    cairo_stroke(cr);
  }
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
      const bool esc = t.path[i].state == NavState::kEscaping;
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

}  // namespace fzm::navigator::simloop
