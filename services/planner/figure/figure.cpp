#include "figure.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace fzm::planner::figure {

namespace {

struct View {
  double min_x, min_y, scale, height;
  double x(double wx) const { return 40.0 + (wx - min_x) * scale; }
  double y(double wy) const { return height - 40.0 - (wy - min_y) * scale; }
};

void polyline(cairo_t* cr, const View& v, const std::vector<Vec2>& pts) {
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i == 0)
      cairo_move_to(cr, v.x(pts[i].x), v.y(pts[i].y));
    else
      cairo_line_to(cr, v.x(pts[i].x), v.y(pts[i].y));
  }
}

}  // namespace

bool write_png(const Scene& scene, const std::string& file, std::string& error) {
  double min_x = std::numeric_limits<double>::infinity(), min_y = min_x, max_x = -min_x, max_y = -min_x;
  auto grow = [&](Vec2 p) {
    min_x = std::min(min_x, p.x);
    min_y = std::min(min_y, p.y);
    max_x = std::max(max_x, p.x);
    max_y = std::max(max_y, p.y);
  };
  for (const auto& s : scene.sectors)
    for (const Vec2& p : s) grow(p);
  for (const auto& b : scene.bodies) grow(b.pose.position());
  for (const auto& [r, p] : scene.paths)
    for (const Vec2& q : p) grow(q);
  if (!std::isfinite(min_x)) {
    min_x = min_y = 0.0;
    max_x = max_y = 1.0;
  }
  const double scale = 40.0;  // px per metre
  const int w = static_cast<int>((max_x - min_x) * scale + 80.0);
  const int h = static_cast<int>((max_y - min_y) * scale + 110.0);
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
  cairo_t* cr = cairo_create(surface);
  const View v{min_x, min_y, scale, static_cast<double>(h) - 30.0};
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  // Sectors: the topological map's local frames, placed for the picture.
  cairo_set_line_width(cr, 1.0);
  for (const auto& s : scene.sectors) {
    polyline(cr, v, s);
    cairo_close_path(cr);
    cairo_set_source_rgb(cr, 0.93, 0.95, 1.0);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.7, 0.75, 0.9);
    cairo_stroke(cr);
  }
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr, 14);
  cairo_set_source_rgb(cr, 0.5, 0.55, 0.75);
  for (const auto& [text, p] : scene.labels) {
    cairo_move_to(cr, v.x(p.x) - 8, v.y(p.y) + 5);
    cairo_show_text(cr, text.c_str());
  }
  // World bodies: walls dark, furniture grey, closed doors red.
  for (const auto& b : scene.bodies) {
    if (b.wall)
      cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
    else if (b.door)
      cairo_set_source_rgb(cr, 0.85, 0.1, 0.1);
    else
      cairo_set_source_rgb(cr, 0.55, 0.55, 0.55);
    if (b.circle) {
      cairo_arc(cr, v.x(b.pose.x), v.y(b.pose.y), b.radius * scale, 0, 2 * M_PI);
    } else {
      const Vec2 c = b.pose.position();
      const Vec2 ax = 0.5 * b.size_x * geometry::heading(b.pose.theta);
      const Vec2 ay = 0.5 * b.size_y * geometry::heading(b.pose.theta + M_PI / 2);
      polyline(cr, v, {c + ax + ay, c - ax + ay, c - ax - ay, c + ax - ay});
      cairo_close_path(cr);
    }
    cairo_fill(cr);
  }
  // Routes (dashed, one per plan revision) and paths driven.
  const double colours[][3] = {{0.0, 0.35, 0.85}, {0.0, 0.6, 0.2}, {0.6, 0.1, 0.7}, {0.85, 0.45, 0.0}};
  std::size_t k = 0;
  for (const auto& [robot, path] : scene.paths) {
    const auto* c = colours[k++ % 4];
    const auto it = scene.routes.find(robot);
    if (it != scene.routes.end()) {
      const double dash[] = {6.0, 4.0};
      cairo_set_dash(cr, dash, 2, 0);
      cairo_set_line_width(cr, 1.5);
      for (std::size_t r = 0; r < it->second.size(); ++r) {
        const double fade = it->second.size() > 1 && r + 1 < it->second.size() ? 0.45 : 1.0;
        cairo_set_source_rgba(cr, c[0], c[1], c[2], fade);
        polyline(cr, v, it->second[r]);
        cairo_stroke(cr);
        for (const Vec2& p : it->second[r]) {
          cairo_arc(cr, v.x(p.x), v.y(p.y), 2.5, 0, 2 * M_PI);
          cairo_fill(cr);
        }
      }
      cairo_set_dash(cr, nullptr, 0, 0);
    }
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    cairo_set_line_width(cr, 2.5);
    polyline(cr, v, path);
    cairo_stroke(cr);
    if (!path.empty()) {
      cairo_arc(cr, v.x(path.front().x), v.y(path.front().y), 0.35 * scale, 0, 2 * M_PI);
      cairo_stroke(cr);
      cairo_arc(cr, v.x(path.back().x), v.y(path.back().y), 0.35 * scale, 0, 2 * M_PI);
      cairo_fill(cr);
      cairo_move_to(cr, v.x(path.front().x) + 16, v.y(path.front().y) - 12);
      cairo_show_text(cr, robot.c_str());
    }
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_font_size(cr, 15);
  cairo_move_to(cr, 40, 24);
  cairo_show_text(cr, scene.title.c_str());
  cairo_destroy(cr);
  const cairo_status_t st = cairo_surface_write_to_png(surface, file.c_str());
  cairo_surface_destroy(surface);
  if (st != CAIRO_STATUS_SUCCESS) {
    error = std::string("cannot write '") + file + "': " + cairo_status_to_string(st);
    return false;
  }
  return true;
}

}  // namespace fzm::planner::figure
