#include "fzm/arm/figure.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

namespace fzm::arm::figure {
namespace {

struct Rgb {
  double r, g, b;
};

Rgb mix(Rgb a, Rgb b, double t) {
  return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t};
}

struct Bounds {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  void add(Point p, double margin = 0.0) {
    x0 = std::min(x0, p.x - margin);
    y0 = std::min(y0, p.y - margin);
    x1 = std::max(x1, p.x + margin);
    y1 = std::max(y1, p.y + margin);
  }
};

// World -> pixels: uniform scale, y up.
struct View {
  double scale, ox, oy;
  int height;
  double px(double x) const { return ox + x * scale; }
  double py(double y) const { return static_cast<double>(height) - (oy + y * scale); }
};

void obstacle_path(cairo_t* cr, const View& v, const Obstacle& o) {
  if (o.radius_m > 0.0) {
    cairo_new_sub_path(cr);
    cairo_arc(cr, v.px(o.centre.x), v.py(o.centre.y), o.radius_m * v.scale, 0, 2 * M_PI);
  } else if (!o.polygon.empty()) {
    cairo_move_to(cr, v.px(o.polygon[0].x), v.py(o.polygon[0].y));
    for (std::size_t i = 1; i < o.polygon.size(); ++i)
      cairo_line_to(cr, v.px(o.polygon[i].x), v.py(o.polygon[i].y));
    cairo_close_path(cr);
  }
}

void draw_arm(cairo_t* cr, const View& v, const std::vector<Point>& pts, double radius_m, Rgb c, double alpha,
              bool dashed = false) {
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  if (dashed) {
    const double d[] = {6.0, 5.0};
    cairo_set_dash(cr, d, 2, 0);
    cairo_set_line_width(cr, 2.0);
  } else {
    cairo_set_line_width(cr, std::max(2.0, 2.0 * radius_m * v.scale));
  }
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
  cairo_move_to(cr, v.px(pts[0].x), v.py(pts[0].y));
  for (std::size_t i = 1; i < pts.size(); ++i) cairo_line_to(cr, v.px(pts[i].x), v.py(pts[i].y));
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
  // Joints.
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    cairo_arc(cr, v.px(pts[i].x), v.py(pts[i].y), std::max(1.5, 0.6 * radius_m * v.scale), 0, 2 * M_PI);
    cairo_set_source_rgba(cr, 1, 1, 1, alpha);
    cairo_fill(cr);
  }
}

}  // namespace

std::vector<Point> forward_kinematics(const ArmGeometry& arm, const std::vector<double>& joints_rad) {
  if (joints_rad.size() != arm.links_m.size()) {
    throw FigureError("figure: " + std::to_string(joints_rad.size()) + " joints for an arm of " +
                      std::to_string(arm.links_m.size()) + " links");
  }
  std::vector<Point> pts{arm.base};
  double phi = arm.base_theta_rad;
  Point p = arm.base;
  for (std::size_t j = 0; j < joints_rad.size(); ++j) {
    phi += joints_rad[j];
    p = {p.x + arm.links_m[j] * std::cos(phi), p.y + arm.links_m[j] * std::sin(phi)};
    pts.push_back(p);
  }
  return pts;
}

std::vector<std::size_t> pose_indices(const std::vector<Frame>& trajectory, std::size_t poses) {
  std::vector<std::size_t> out;
  if (trajectory.empty() || poses == 0) return out;
  const double first = static_cast<double>(trajectory.front().step);
  const double last = static_cast<double>(trajectory.back().step);
  std::size_t i = 0;
  for (std::size_t k = 0; k < poses; ++k) {
    const double want =
        poses == 1 ? last : first + (last - first) * static_cast<double>(k) / static_cast<double>(poses - 1);
    while (i + 1 < trajectory.size() && static_cast<double>(trajectory[i].step) < want) ++i;
    if (out.empty() || out.back() != i) out.push_back(i);
  }
  return out;
}

void write_png(const Scene& scene, const std::filesystem::path& file, const Options& options) {
  if (scene.trajectory.empty()) throw FigureError("figure: the trajectory is empty");
  if (options.width_px < 100 || options.height_px < 100)
    throw FigureError("figure: at least 100 x 100 pixels");

  // Everything the arm can reach, plus the obstacles.
  Bounds b;
  double reach = 0.0;
  for (const double l : scene.arm.links_m) reach += l;
  b.add(scene.arm.base, reach + scene.arm.link_radius_m);
  for (const Obstacle& o : scene.obstacles) {
    if (o.radius_m > 0.0) b.add(o.centre, o.radius_m);
    for (const Point& p : o.polygon) b.add(p);
  }
  const int w = options.width_px, h = options.height_px;
  const double header = 56.0, margin = 24.0;
  const double sx = (w - 2 * margin) / (b.x1 - b.x0), sy = (h - 2 * margin - header) / (b.y1 - b.y0);
  const double scale = std::min(sx, sy);
  const View v{scale, margin + ((w - 2 * margin) - scale * (b.x1 - b.x0)) / 2 - b.x0 * scale,
               margin + ((h - 2 * margin - header) - scale * (b.y1 - b.y0)) / 2 - b.y0 * scale, h};

  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h), cairo_surface_destroy);
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> ctx(cairo_create(surface.get()), cairo_destroy);
  cairo_t* cr = ctx.get();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);

  // Reach circle and axes at the base.
  cairo_set_line_width(cr, 1.0);
  cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
  const double d[] = {4.0, 4.0};
  cairo_set_dash(cr, d, 2, 0);
  cairo_arc(cr, v.px(scene.arm.base.x), v.py(scene.arm.base.y), reach * scale, 0, 2 * M_PI);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);

  const std::vector<std::size_t> drawn = pose_indices(scene.trajectory, options.poses);
  const Rgb early{0.62, 0.75, 0.92}, late{0.05, 0.15, 0.55};

  // Static obstacles once; moving ones at the steps of the drawn poses.
  for (const Obstacle& o : scene.obstacles) {
    if (o.moving) continue;
    obstacle_path(cr, v, o);
    cairo_set_source_rgb(cr, 0.55, 0.55, 0.55);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    cairo_set_line_width(cr, 1.5);
    cairo_stroke(cr);
  }
  for (std::size_t n = 0; n < drawn.size(); ++n) {
    const std::uint64_t step = scene.trajectory[drawn[n]].step;
    const double t = drawn.size() > 1 ? static_cast<double>(n) / static_cast<double>(drawn.size() - 1) : 1.0;
    // The newest snapshot of each moving obstacle at or before this step.
    std::vector<const Obstacle*> at;
    for (const Obstacle& o : scene.obstacles) {
      if (!o.moving || o.step > step) continue;
      auto it = std::find_if(at.begin(), at.end(), [&](const Obstacle* p) { return p->id == o.id; });
      if (it == at.end()) {
        at.push_back(&o);
      } else if ((*it)->step <= o.step) {
        *it = &o;
      }
    }
    for (const Obstacle* o : at) {
      obstacle_path(cr, v, *o);
      const Rgb c = mix({0.98, 0.8, 0.55}, {0.8, 0.4, 0.0}, t);
      cairo_set_source_rgba(cr, c.r, c.g, c.b, 0.55);
      cairo_fill(cr);
    }
  }

  // Target pose, dashed red.
  if (scene.target_rad && scene.target_rad->size() == scene.arm.links_m.size()) {
    draw_arm(cr, v, forward_kinematics(scene.arm, *scene.target_rad), scene.arm.link_radius_m,
             {0.85, 0.1, 0.1}, 0.9, true);
  }
  // The arm at intervals, light (early) to dark (late); start green, end blue.
  for (std::size_t n = 0; n < drawn.size(); ++n) {
    const Frame& f = scene.trajectory[drawn[n]];
    const double t = drawn.size() > 1 ? static_cast<double>(n) / static_cast<double>(drawn.size() - 1) : 1.0;
    Rgb c = mix(early, late, t);
    if (n == 0) c = {0.1, 0.6, 0.2};
    draw_arm(cr, v, forward_kinematics(scene.arm, f.joints_rad), scene.arm.link_radius_m, c,
             n == 0 ? 0.9 : 0.75);
  }
  // Tool-tip path over every recorded frame.
  cairo_set_source_rgba(cr, 0.05, 0.15, 0.55, 0.5);
  cairo_set_line_width(cr, 1.0);
  for (std::size_t i = 0; i < scene.trajectory.size(); ++i) {
    const Point tip = forward_kinematics(scene.arm, scene.trajectory[i].joints_rad).back();
    if (i == 0) {
      cairo_move_to(cr, v.px(tip.x), v.py(tip.y));
    } else {
      cairo_line_to(cr, v.px(tip.x), v.py(tip.y));
    }
  }
  cairo_stroke(cr);
  // Base.
  cairo_rectangle(cr, v.px(scene.arm.base.x) - 7, v.py(scene.arm.base.y) - 7, 14, 14);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_fill(cr);
  // Contacts.
  cairo_set_source_rgb(cr, 0.9, 0.0, 0.0);
  cairo_set_line_width(cr, 2.5);
  for (const Point& p : scene.collisions) {
    cairo_move_to(cr, v.px(p.x) - 6, v.py(p.y) - 6);
    cairo_line_to(cr, v.px(p.x) + 6, v.py(p.y) + 6);
    cairo_move_to(cr, v.px(p.x) - 6, v.py(p.y) + 6);
    cairo_line_to(cr, v.px(p.x) + 6, v.py(p.y) - 6);
  }
  cairo_stroke(cr);

  // Title, caption, legend.
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr, 16);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_move_to(cr, margin, 24);
  cairo_show_text(cr, scene.title.c_str());
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 12);
  std::string legend = "steps " + std::to_string(scene.trajectory.front().step) + "-" +
                       std::to_string(scene.trajectory.back().step) + ", " + std::to_string(drawn.size()) +
                       " poses (green start, light to dark), target dashed red";
  if (!scene.caption.empty()) legend = scene.caption + "  |  " + legend;
  cairo_move_to(cr, margin, 44);
  cairo_show_text(cr, legend.c_str());

  cairo_surface_flush(surface.get());
  if (file.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(file.parent_path(), ec);
  }
  const cairo_status_t st = cairo_surface_write_to_png(surface.get(), file.c_str());
  if (st != CAIRO_STATUS_SUCCESS) {
    throw FigureError("figure: cannot write " + file.string() + ": " + cairo_status_to_string(st));
  }
}

}  // namespace fzm::arm::figure
