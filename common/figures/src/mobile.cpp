#include <algorithm>
#include <cmath>

#include "canvas.hpp"
#include "fzm/figures/mobile.hpp"

namespace fzm::figures {

using namespace detail;

Bounds scene_bounds(const MobileScene& scene) {
  Bounds b;
  for (const Sector& sector : scene.sectors) {
    for (const Point& p : sector.outline) b.add(p);
  }
  for (const Route& route : scene.routes) {
    for (const Point& p : route.targets) b.add(p);
  }
  for (const Body& body : scene.bodies) b.add_shape(body.shape);
  for (const Gateway& g : scene.gateways) b.add(g.centre, g.width_m / 2);
  for (const MovingTrace& t : scene.moving) {
    for (const Shape& s : t.footprints) b.add_shape(s);
  }
  for (const RobotPath& r : scene.robots) {
    for (const PathSample& s : r.samples) b.add(s.position, r.radius_m);
    if (r.goal) b.add(*r.goal, std::max(r.goal_tolerance_m, 0.2));
  }
  return b;
}

Viewport viewport(const MobileScene& scene, const MobileOptions& options) {
  const Bounds region = options.region ? *options.region : scene_bounds(scene);
  if (!region.valid) throw FigureError("figure: the scene is empty");
  return Viewport::fit(region, options.width_px, options.height_px);
}

Rgb speed_colour(double speed_mps, double max_speed_mps) {
  // Piecewise linear through blue, cyan, green, yellow, red (a jet-like scale
  // whose colours stay apart from the grey obstacles and the white floor).
  static constexpr Rgb kStops[] = {
      {0.10, 0.20, 0.85}, {0.00, 0.70, 0.85}, {0.10, 0.70, 0.15}, {0.95, 0.75, 0.00}, {0.85, 0.05, 0.05}};
  constexpr int kLast = 4;
  double t = max_speed_mps > 0.0 ? std::abs(speed_mps) / max_speed_mps : 0.0;
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * kLast;
  const int i = std::min(static_cast<int>(t), kLast - 1);
  const double f = t - i;
  const Rgb a = kStops[i], b = kStops[i + 1];
  return {a.r + (b.r - a.r) * f, a.g + (b.g - a.g) * f, a.b + (b.b - a.b) * f};
}

std::vector<std::size_t> footprint_indices(const std::vector<PathSample>& samples, std::size_t count) {
  return evenly_spaced(
      samples.size(), [&](std::size_t i) { return samples[i].step; }, count);
}

namespace {

// The whole figure onto `cr` (any surface of options.width_px × height_px).
void draw(cairo_t* cr, const MobileScene& scene, const MobileOptions& options, const Viewport& v) {
  const int w = options.width_px, h = options.height_px;
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);

  double vmax = options.max_speed_mps;
  if (vmax <= 0.0) {
    for (const RobotPath& r : scene.robots) {
      for (const PathSample& s : r.samples) vmax = std::max(vmax, std::abs(s.speed_mps));
    }
  }

  // Sectors of the topological map: pale fills with their ids, under the bodies.
  for (const Sector& sector : scene.sectors) {
    if (sector.outline.size() < 3) continue;
    Shape outline;
    outline.polygon = sector.outline;
    shape_path(cr, v, outline);
    set(cr, {0.90, 0.93, 1.0});
    cairo_fill_preserve(cr);
    set(cr, {0.62, 0.68, 0.88});
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
  }
  // Static bodies: walls dark, obstacles grey, closed door leaves red.
  for (const Body& b : scene.bodies) {
    shape_path(cr, v, b.shape);
    switch (b.kind) {
      case BodyKind::kWall:
        set(cr, {0.25, 0.25, 0.25});
        cairo_fill_preserve(cr);
        cairo_set_line_width(cr, 1.0);
        cairo_stroke(cr);
        break;
      case BodyKind::kDoorLeaf:
        set(cr, {0.80, 0.15, 0.15});
        cairo_fill_preserve(cr);
        cairo_set_line_width(cr, 2.0);
        cairo_stroke(cr);
        break;
      case BodyKind::kObstacle:
        set(cr, {0.62, 0.62, 0.62});
        cairo_fill_preserve(cr);
        set(cr, {0.3, 0.3, 0.3});
        cairo_set_line_width(cr, 1.2);
        cairo_stroke(cr);
        break;
    }
  }
  // Sector ids over the bodies (a label must not hide under furniture).
  for (const Sector& sector : scene.sectors) {
    if (sector.outline.empty()) continue;
    Point c;
    for (const Point& p : sector.outline) {
      c.x += p.x / static_cast<double>(sector.outline.size());
      c.y += p.y / static_cast<double>(sector.outline.size());
    }
    const Point at = v.to_pixel(c);
    set(cr, {0.45, 0.5, 0.72});
    text(cr, at.x - 8, at.y + 4, sector.id, 12, true);
  }
  // Gateways: a bar across the gap, green when open, red when closed.
  for (const Gateway& g : scene.gateways) {
    const double c = std::cos(g.direction_rad), s = std::sin(g.direction_rad);
    const Point a = v.to_pixel({g.centre.x - c * g.width_m / 2, g.centre.y - s * g.width_m / 2});
    const Point b = v.to_pixel({g.centre.x + c * g.width_m / 2, g.centre.y + s * g.width_m / 2});
    const double dash[] = {5.0, 4.0};
    cairo_set_dash(cr, dash, g.open ? 2 : 0, 0);
    set(cr, g.open ? Rgb{0.2, 0.65, 0.3} : Rgb{0.8, 0.15, 0.15});
    cairo_set_line_width(cr, g.open ? 1.5 : 3.0);
    cairo_move_to(cr, a.x, a.y);
    cairo_line_to(cr, b.x, b.y);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    std::string label = g.id;
    if (g.closed_at_step) label += " closed @" + std::to_string(*g.closed_at_step);
    const Point m = v.to_pixel(g.centre);
    set(cr, {0.2, 0.2, 0.2});
    text(cr, m.x + 4, m.y - 4, label, 10);
  }
  // Moving obstacles: the trace of the centre, footprints faint at intervals.
  for (const MovingTrace& t : scene.moving) {
    if (t.footprints.empty()) continue;
    const std::size_t n = t.footprints.size();
    const std::size_t every = std::max<std::size_t>(1, n / std::max<std::size_t>(1, options.footprints));
    for (std::size_t i = 0; i < n; i += every) {
      shape_path(cr, v, t.footprints[i]);
      set(cr, {0.95, 0.55, 0.1}, 0.25);
      cairo_fill(cr);
    }
    shape_path(cr, v, t.footprints.back());
    set(cr, {0.9, 0.5, 0.05}, 0.6);
    cairo_fill(cr);
    set(cr, {0.75, 0.35, 0.0});
    dashed_polyline(
        cr, v, n, [&](std::size_t i) { return t.footprints[i].centre; }, 1.5, 3.0, 3.0);
  }
  // The navigators' moving tracks: a teal ring where each was believed to
  // be, a line to where its velocity would take it in 1 s.
  for (const TrackMark& t : scene.tracks) {
    const Point p = v.to_pixel(t.position);
    const Point q = v.to_pixel({t.position.x + t.velocity.x, t.position.y + t.velocity.y});
    set(cr, {0.0, 0.55, 0.55}, 0.8);
    cairo_set_line_width(cr, 1.2);
    cairo_new_sub_path(cr);
    cairo_arc(cr, p.x, p.y, 3.5, 0, 2 * kPi);
    cairo_stroke(cr);
    cairo_move_to(cr, p.x, p.y);
    cairo_line_to(cr, q.x, q.y);
    cairo_stroke(cr);
  }
  // Plans: each revision's step targets joined by a dashed purple line
  // (superseded revisions faded), a dot at every target.
  for (const Route& route : scene.routes) {
    if (route.targets.empty()) continue;
    const double alpha = route.current ? 0.9 : 0.35;
    set(cr, {0.45, 0.15, 0.7}, alpha);
    dashed_polyline(
        cr, v, route.targets.size(), [&](std::size_t i) { return route.targets[i]; }, 1.8, 7.0, 4.0);
    for (const Point& t : route.targets) {
      const Point p = v.to_pixel(t);
      cairo_new_sub_path(cr);
      cairo_arc(cr, p.x, p.y, 3.0, 0, 2 * kPi);
      cairo_fill(cr);
    }
  }
  // Robots: footprints at intervals, the path coloured by speed, start and goal.
  for (const RobotPath& r : scene.robots) {
    if (r.goal) {
      const Point g = v.to_pixel(*r.goal);
      if (r.goal_tolerance_m > 0.0) {
        cairo_new_sub_path(cr);
        cairo_arc(cr, g.x, g.y, r.goal_tolerance_m * v.scale, 0, 2 * kPi);
        set(cr, {0.85, 0.1, 0.1}, 0.12);
        cairo_fill(cr);
      }
      set(cr, {0.85, 0.1, 0.1});
      cairo_set_line_width(cr, 2.5);
      cross(cr, g, 7);
      cairo_stroke(cr);
    }
    if (r.samples.empty()) continue;
    for (const std::size_t i : footprint_indices(r.samples, options.footprints)) {
      const PathSample& s = r.samples[i];
      const Point c = v.to_pixel(s.position);
      cairo_new_sub_path(cr);
      cairo_arc(cr, c.x, c.y, r.radius_m * v.scale, 0, 2 * kPi);
      set(cr, {0.3, 0.3, 0.5}, 0.08);
      cairo_fill_preserve(cr);
      set(cr, {0.3, 0.3, 0.5}, 0.6);
      cairo_set_line_width(cr, 1.0);
      cairo_stroke(cr);
      // Heading tick.
      const Point tip = v.to_pixel({s.position.x + r.radius_m * std::cos(s.theta_rad),
                                    s.position.y + r.radius_m * std::sin(s.theta_rad)});
      cairo_move_to(cr, c.x, c.y);
      cairo_line_to(cr, tip.x, tip.y);
      cairo_stroke(cr);
    }
    cairo_set_line_width(cr, 3.0);
    for (std::size_t i = 1; i < r.samples.size(); ++i) {
      const Point a = v.to_pixel(r.samples[i - 1].position), b = v.to_pixel(r.samples[i].position);
      set(cr, speed_colour(r.samples[i].speed_mps, vmax));
      cairo_move_to(cr, a.x, a.y);
      cairo_line_to(cr, b.x, b.y);
      cairo_stroke(cr);
    }
    const Point start = v.to_pixel(r.samples.front().position);
    cairo_new_sub_path(cr);
    cairo_arc(cr, start.x, start.y, 6, 0, 2 * kPi);
    set(cr, {0.05, 0.55, 0.15});
    cairo_fill_preserve(cr);
    set(cr, {0, 0, 0});
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
    set(cr, {0.1, 0.1, 0.1});
    text(cr, start.x + 8, start.y + 14, r.id, 11, true);
  }
  // Contacts.
  set(cr, {0.9, 0.0, 0.0});
  cairo_set_line_width(cr, 2.5);
  for (const Point& p : scene.collisions) cross(cr, v.to_pixel(p), 6);
  cairo_stroke(cr);

  // Title, caption, speed scale, metre bar.
  set(cr, {0, 0, 0});
  text(cr, 24, 24, scene.title, 16, true);
  text(cr, 24, 44, scene.caption, 11);
  const double bar_w = 160, bar_x = w - 24 - bar_w, bar_y = 14;
  for (int i = 0; i < 40; ++i) {
    set(cr, speed_colour(vmax * i / 39.0, vmax));
    cairo_rectangle(cr, bar_x + bar_w * i / 40.0, bar_y, bar_w / 40.0 + 0.5, 10);
    cairo_fill(cr);
  }
  set(cr, {0, 0, 0});
  text(cr, bar_x - 4, bar_y + 24, "0", 10);
  text(cr, bar_x + bar_w - 40, bar_y + 24, fixed(vmax, 2) + " m/s", 10);
  const double metre = v.scale;
  cairo_set_line_width(cr, 2.0);
  cairo_move_to(cr, 24, h - 10);
  cairo_line_to(cr, 24 + metre, h - 10);
  cairo_stroke(cr);
  text(cr, 28 + metre, h - 6, "1 m", 10);
  text(cr, 70 + metre, h - 6,
       "path coloured by speed; footprint at " + std::to_string(options.footprints) +
           " instants; start green, goal red cross; moving obstacles orange" +
           (scene.routes.empty() ? "" : "; plan dashed purple") +
           (scene.tracks.empty() ? "" : "; tracks teal, their velocity 1 s ahead"),
       10);
}

}  // namespace

void write_png(const MobileScene& scene, const std::filesystem::path& file, const MobileOptions& options) {
  check_size(options.width_px, options.height_px);
  const Viewport v = viewport(scene, options);
  Canvas canvas(file, FileFormat::kPng, options.width_px, options.height_px);
  draw(canvas.cr(), scene, options, v);
  canvas.write();
}

void write_figure(const MobileScene& scene, const std::filesystem::path& file, const MobileOptions& options) {
  const FileFormat format = format_of(file);
  check_size(options.width_px, options.height_px);
  const Viewport v = viewport(scene, options);
  Canvas canvas(file, format, options.width_px, options.height_px);
  draw(canvas.cr(), scene, options, v);
  canvas.write();
}

}  // namespace fzm::figures
