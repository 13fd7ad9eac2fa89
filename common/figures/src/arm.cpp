#include <algorithm>
#include <cmath>

#include "canvas.hpp"
#include "fzm/figures/arm.hpp"

namespace fzm::figures {

using namespace detail;

namespace {

void obstacle_path(cairo_t* cr, const Viewport& v, const ArmObstacle& o) {
  shape_path(cr, v, {o.centre, o.radius_m, o.polygon});
}

void draw_arm(cairo_t* cr, const Viewport& v, const std::vector<Point>& pts, double radius_m, Rgb c,
              double alpha, bool dashed = false) {
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  if (dashed) {
    const double d[] = {6.0, 5.0};
    cairo_set_dash(cr, d, 2, 0);
    cairo_set_line_width(cr, 2.0);
  } else {
    cairo_set_line_width(cr, std::max(2.0, 2.0 * radius_m * v.scale));
  }
  set(cr, c, alpha);
  const Point p0 = v.to_pixel(pts[0]);
  cairo_move_to(cr, p0.x, p0.y);
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const Point p = v.to_pixel(pts[i]);
    cairo_line_to(cr, p.x, p.y);
  }
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
  // Joints.
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const Point p = v.to_pixel(pts[i]);
    cairo_arc(cr, p.x, p.y, std::max(1.5, 0.6 * radius_m * v.scale), 0, 2 * kPi);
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

std::vector<std::size_t> pose_indices(const std::vector<ArmFrame>& trajectory, std::size_t poses) {
  return evenly_spaced(
      trajectory.size(), [&](std::size_t i) { return trajectory[i].step; }, poses);
}

void write_png(const ArmScene& scene, const std::filesystem::path& file, const ArmOptions& options) {
  if (scene.trajectory.empty()) throw FigureError("figure: the trajectory is empty");
  check_size(options.width_px, options.height_px);

  // Everything the arm can reach, plus the obstacles.
  Bounds b;
  double reach = 0.0;
  for (const double l : scene.arm.links_m) reach += l;
  b.add(scene.arm.base, reach + scene.arm.link_radius_m);
  for (const ArmObstacle& o : scene.obstacles) {
    if (o.radius_m > 0.0) b.add(o.centre, o.radius_m);
    for (const Point& p : o.polygon) b.add(p);
  }
  const int w = options.width_px, h = options.height_px;
  const double margin = 24.0;
  const Viewport v = Viewport::fit(b, w, h, margin, 56.0);

  Canvas canvas(file, FileFormat::kPng, w, h);
  cairo_t* cr = canvas.cr();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);

  // Reach circle and axes at the base.
  const Point base = v.to_pixel(scene.arm.base);
  cairo_set_line_width(cr, 1.0);
  cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
  const double d[] = {4.0, 4.0};
  cairo_set_dash(cr, d, 2, 0);
  cairo_arc(cr, base.x, base.y, reach * v.scale, 0, 2 * kPi);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);

  const std::vector<std::size_t> drawn = pose_indices(scene.trajectory, options.poses);
  const Rgb early{0.62, 0.75, 0.92}, late{0.05, 0.15, 0.55};

  // Static obstacles once; moving ones at the steps of the drawn poses.
  for (const ArmObstacle& o : scene.obstacles) {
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
    std::vector<const ArmObstacle*> at;
    for (const ArmObstacle& o : scene.obstacles) {
      if (!o.moving || o.step > step) continue;
      auto it = std::find_if(at.begin(), at.end(), [&](const ArmObstacle* p) { return p->id == o.id; });
      if (it == at.end()) {
        at.push_back(&o);
      } else if ((*it)->step <= o.step) {
        *it = &o;
      }
    }
    for (const ArmObstacle* o : at) {
      obstacle_path(cr, v, *o);
      set(cr, mix({0.98, 0.8, 0.55}, {0.8, 0.4, 0.0}, t), 0.55);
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
    const ArmFrame& f = scene.trajectory[drawn[n]];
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
    const Point tip = v.to_pixel(forward_kinematics(scene.arm, scene.trajectory[i].joints_rad).back());
    if (i == 0) {
      cairo_move_to(cr, tip.x, tip.y);
    } else {
      cairo_line_to(cr, tip.x, tip.y);
    }
  }
  cairo_stroke(cr);
  // Base.
  cairo_rectangle(cr, base.x - 7, base.y - 7, 14, 14);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_fill(cr);
  // Contacts.
  cairo_set_source_rgb(cr, 0.9, 0.0, 0.0);
  cairo_set_line_width(cr, 2.5);
  for (const Point& p : scene.collisions) cross(cr, v.to_pixel(p), 6);
  cairo_stroke(cr);

  // Title, caption, legend.
  cairo_set_source_rgb(cr, 0, 0, 0);
  text(cr, margin, 24, scene.title, 16, true);
  std::string legend = "steps " + std::to_string(scene.trajectory.front().step) + "-" +
                       std::to_string(scene.trajectory.back().step) + ", " + std::to_string(drawn.size()) +
                       " poses (green start, light to dark), target dashed red";
  if (!scene.caption.empty()) legend = scene.caption + "  |  " + legend;
  text(cr, margin, 44, legend, 12);
  canvas.write();
}

}  // namespace fzm::figures
