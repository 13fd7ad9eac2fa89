#include "fzm/navigator/planned_escape.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "fzm/navigator/conventions.hpp"

namespace fzm::navigator {

namespace {

constexpr double kStopMarginM = 0.05;       // the braking cap stops this short of what is ahead
constexpr double kBodyMarginM = 0.01;       // ... for the footprint grown by this
constexpr std::size_t kNearestSearch = 40;  // path cells searched ahead for the one nearest the robot
constexpr double kBubbleM = 0.04;           // readings ahead are kept this far off ...
constexpr double kBrakeMps2 = 0.4;          // ... braking at this rate
constexpr double kBlockedAheadM = 1.5;  // a newly blocked cell this far along the path forces a new search

}  // namespace

OccupancyParams occupancy_params(const NavigatorParams& params) {
  const PlanParams& q = params.escape.plan;
  OccupancyParams m;
  m.join_m = 2.0 * params.footprint_radius_m;
  m.resolution_m = q.resolution_m;
  m.window_m = q.window_m;
  m.max_range_m = q.max_range_m;
  return m;
}

PlanCosts plan_costs(const NavigatorParams& params) {
  const PlanParams& q = params.escape.plan;
  PlanCosts k;
  k.inscribed_m = params.footprint_radius_m + q.inscribed_margin_m;
  k.inflation_m = q.inflation_m;
  k.cost_weight = q.cost_weight;
  return k;
}

PlannedEscape::PlannedEscape(const BehaviorContext& c)
    : params_(c.params.escape),
      clear_radius_m_(c.params.tracking.enabled ? c.params.tracking.clear_radius_m : 0.0),
      clear_trail_s_(c.params.tracking.enabled ? c.params.tracking.clear_trail_s : 0.0),
      footprint_m_(c.params.footprint_radius_m),
      costs_(plan_costs(c.params)),
      memory_(occupancy_params(c.params)),
      planner_(memory_.size()) {}

void PlannedEscape::observe(const Perception& p) noexcept {
  if (p.scan == nullptr) return;
  memory_.follow(p.x_m, p.y_m);
  memory_.insert(*p.scan, p.x_m, p.y_m, p.heading_rad, footprint_m_);
  if (clear_radius_m_ > 0.0 && clear_trail_s_ > 0.0) clear_trails(p);
}

// A mover's trail: the cells within clear_radius_m of the segment it
// covered over the last clear_trail_s (at its estimated velocity) and
// farther than that from where it is now. The track point is the centroid
// of its returns (its near surface), so the radius covers the body behind it.
void PlannedEscape::clear_trails(const Perception& p) noexcept {
  const double r = clear_radius_m_, r2 = r * r;
  for (const Track& t : p.tracks) {
    if (!t.confirmed || !t.moving) continue;
    const Eigen::Vector2d b = t.position, a = b - t.velocity * clear_trail_s_;
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    const Cell lo = memory_.cell_of(std::min(a.x(), b.x()) - r, std::min(a.y(), b.y()) - r);
    const Cell hi = memory_.cell_of(std::max(a.x(), b.x()) + r, std::max(a.y(), b.y()) + r);
    for (int j = std::max(lo.j, 0); j <= std::min(hi.j, memory_.size() - 1); ++j) {
      for (int i = std::max(lo.i, 0); i <= std::min(hi.i, memory_.size() - 1); ++i) {
        const Eigen::Vector2d c(memory_.x_of(i), memory_.y_of(j));
        if ((c - b).squaredNorm() <= r2) continue;  // where it is now: still occupied
        const double u = len2 > 0.0 ? std::clamp((c - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
        if ((c - (a + u * ab)).squaredNorm() <= r2) memory_.forget({i, j});
      }
    }
  }
}

void PlannedEscape::activate(const Perception& p) noexcept {
  hit_distance_ = p.goal_distance_m;
  turn_sign_ = 0;
  stall_x_ = p.x_m;
  stall_y_ = p.y_m;
  stall_t_ = p.time_s;
  replan(p);
}

void PlannedEscape::replan(const Perception& p) noexcept {
  memory_.update_clearance();
  result_ = planner_.plan(memory_, costs_, p.x_m, p.y_m, p.goal_x_m, p.goal_y_m);
  ++plans_;
  planned_at_s_ = p.time_s;
  planned_moves_ = memory_.moves();
  along_ = 0;
}

// A cell the last scan found occupied lies within the inscribed radius of
// the way ahead (the clearances the path was planned on are older).
bool PlannedEscape::path_blocked(std::size_t from) const noexcept {
  if (memory_.newly_occupied_overflow()) return true;
  const auto fresh = memory_.newly_occupied();
  if (fresh.empty()) return false;
  const auto& path = planner_.path();
  const auto cells = static_cast<std::size_t>(kBlockedAheadM / memory_.resolution_m());
  const double r = costs_.inscribed_m / memory_.resolution_m();
  const double r2 = r * r;
  for (std::size_t k = from; k < path.size() && k < from + cells; ++k) {
    for (const Cell& c : fresh) {
      const double di = c.i - path[k].i, dj = c.j - path[k].j;
      if (di * di + dj * dj < r2) return true;
    }
  }
  return false;
}

Motion PlannedEscape::compute(const Perception& p) noexcept {
  if (p.scan == nullptr) return {};
  if (std::hypot(p.x_m - stall_x_, p.y_m - stall_y_) >= params_.stall_distance_m) {
    stall_x_ = p.x_m;
    stall_y_ = p.y_m;
    stall_t_ = p.time_s;
  }
  if (p.time_s - planned_at_s_ >= params_.plan.replan_s || memory_.moves() != planned_moves_ ||
      path_blocked(along_)) {
    replan(p);
  }
  const auto& path = planner_.path();
  Motion m;
  if (result_ == PlanResult::kNone || path.empty()) {
    // Nowhere to go on the map: stand and look round (the ring sees more
    // as it turns; failed() hands back after stall_s).
    m.delta_heading_rad = std::numbers::pi / 8.0;
    m.delta_speed_mps = -p.speed_mps;
    return m;
  }
  // The path cell nearest the robot, a little way ahead of the last one.
  double best = std::numeric_limits<double>::infinity();
  const std::size_t from = along_;
  for (std::size_t k = from; k < path.size() && k < from + kNearestSearch; ++k) {
    const double d = std::hypot(memory_.x_of(path[k].i) - p.x_m, memory_.y_of(path[k].j) - p.y_m);
    if (d < best) {
      best = d;
      along_ = k;
    }
  }
  // The look-ahead point: the first cell carrot_m from the robot, else the
  // path's end (or the goal itself, when the path reaches it).
  double cx = memory_.x_of(path.back().i), cy = memory_.y_of(path.back().j);
  if (result_ == PlanResult::kReached) {
    cx = p.goal_x_m;
    cy = p.goal_y_m;
  }
  for (std::size_t k = along_; k < path.size(); ++k) {
    const double x = memory_.x_of(path[k].i), y = memory_.y_of(path[k].j);
    if (std::hypot(x - p.x_m, y - p.y_m) >= params_.plan.carrot_m) {
      cx = x;
      cy = y;
      break;
    }
  }
  const double dir = geometry::wrap_angle(std::atan2(cy - p.y_m, cx - p.x_m) - p.heading_rad);
  const double v_max = std::min(params_.speed_mps, p.max_speed_mps);
  const FreeRunGeometry body{footprint_m_, footprint_m_ + kBodyMarginM, 2.0 * footprint_m_};
  m = drive_towards(dir, v_max, p, body, kStopMarginM, turn_sign_);
  // A bubble round the body: no reading in the forward half may be
  // approached faster than the robot could stop short of kBubbleM from it
  // (a reading at bearing g closes at v cos g). Below the ring's range_min a
  // reading says nothing more, and a corner between two beams is not seen at
  // all, so the robot keeps off rather than relying on the last centimetres.
  const std::size_t n = p.scan->ranges_m.size();
  double v_cap = std::numeric_limits<double>::infinity();
  for (std::size_t b = 0; b < n; ++b) {
    const double r = usable_range(p.scan->ranges_m[b], p.scan->range_min_m);
    if (!(r < 1.0)) continue;
    const double c = std::cos(p.scan->angle_min_rad + static_cast<double>(b) * p.scan->angle_increment_rad);
    if (c <= 0.0) continue;
    v_cap = std::min(v_cap, std::sqrt(2.0 * kBrakeMps2 * std::max(0.0, r - kBubbleM)) / c);
  }
  const double v = std::min(p.speed_mps + m.delta_speed_mps, v_cap);
  m.delta_speed_mps = v - p.speed_mps;
  return m;
}

bool PlannedEscape::line_clear(double x, double y, double gx, double gy, double clearance_m) const noexcept {
  const double length = std::hypot(gx - x, gy - y);
  const double step = 0.5 * memory_.resolution_m();
  const auto steps = static_cast<std::size_t>(std::ceil(length / step));
  for (std::size_t k = 0; k <= steps; ++k) {
    const double t = steps == 0 ? 1.0 : static_cast<double>(k) / static_cast<double>(steps);
    const Cell c = memory_.cell_of(x + t * (gx - x), y + t * (gy - y));
    if (!memory_.inside(c)) return true;  // beyond what the map knows
    if (memory_.occupied(c) || static_cast<double>(memory_.clearance(c)) < clearance_m) return false;
  }
  return true;
}

bool PlannedEscape::done(const Perception& p) const noexcept {
  if (!(p.goal_distance_m < hit_distance_ - params_.leave_margin_m)) return false;
  // The clearances are those of the last search; a window that has moved
  // since holds none (the next step searches again).
  if (memory_.moves() != planned_moves_) return false;
  return line_clear(p.x_m, p.y_m, p.goal_x_m, p.goal_y_m,
                    costs_.inscribed_m + params_.plan.leave_clearance_m);
}

bool PlannedEscape::failed(const Perception& p) const noexcept {
  if (params_.stall_s > 0.0 && p.time_s - stall_t_ >= params_.stall_s) return true;
  if (result_ == PlanResult::kClosest && !planner_.path().empty()) {
    const Cell end = planner_.path().back();
    return std::hypot(memory_.x_of(end.i) - p.x_m, memory_.y_of(end.j) - p.y_m) <
           2.0 * memory_.resolution_m();
  }
  return false;
}

}  // namespace fzm::navigator
