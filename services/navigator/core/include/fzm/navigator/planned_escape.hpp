#pragma once
/// @file
/// Escape by planning on a short-term map (beyond the chapter, like
/// WallFollow): while the goal is pursued, every scan goes into an
/// OccupancyMemory; when the robot is stuck, a GridPlanner search on that
/// map (unknown cells free) gives a way to the goal, which the robot follows
/// with a look-ahead point, searching again every replan_s and whenever a
/// newly seen obstacle lies on the way. It leaves — the chapter's fuzzy
/// seek takes over again — once it is closer to the goal than where it got
/// stuck and the map's straight line to the goal is clear. A reactive
/// navigator forgets the trap it has just left; the map is what lets the
/// escape not walk back into it. Id "plan".

#include <cstdint>

#include "fzm/navigator/behavior.hpp"
#include "fzm/navigator/grid_planner.hpp"
#include "fzm/navigator/occupancy_memory.hpp"

namespace fzm::navigator {

/// The map and the search costs the "plan" escape builds from the
/// navigator's parameters (escape.plan.*, footprint_radius_m); the
/// benchmarks use the same.
OccupancyParams occupancy_params(const NavigatorParams& params);
PlanCosts plan_costs(const NavigatorParams& params);

class PlannedEscape final : public Behavior {
 public:
  explicit PlannedEscape(const BehaviorContext& context);
  std::string_view type() const noexcept override { return "plan"; }
  void observe(const Perception& p) noexcept override;
  void activate(const Perception& p) noexcept override;
  Motion compute(const Perception& p) noexcept override;
  bool done(const Perception& p) const noexcept override;
  /// No way found, at the end of a path that does not reach the goal, or
  /// no headway (not stall_distance_m from where it was stall_s ago).
  bool failed(const Perception& p) const noexcept override;

  const OccupancyMemory& memory() const noexcept { return memory_; }
  const GridPlanner& planner() const noexcept { return planner_; }
  PlanResult last_result() const noexcept { return result_; }
  std::uint64_t plans() const noexcept { return plans_; }

 private:
  void replan(const Perception& p) noexcept;
  bool path_blocked(std::size_t from) const noexcept;
  /// The map's straight line from (x, y) to the goal keeps `clearance_m`
  /// from every known obstacle (up to the window's edge).
  bool line_clear(double x, double y, double gx, double gy, double clearance_m) const noexcept;

  /// Forgets the cells moving tracks left (tracking.clear_radius_m,
  /// clear_trail_s).
  void clear_trails(const Perception& p) noexcept;

  EscapeParams params_;
  double clear_radius_m_ = 0.0, clear_trail_s_ = 0.0;
  double footprint_m_;
  PlanCosts costs_;
  OccupancyMemory memory_;
  GridPlanner planner_;
  PlanResult result_ = PlanResult::kNone;
  std::uint64_t plans_ = 0;
  double planned_at_s_ = 0.0;
  std::uint64_t planned_moves_ = 0;
  std::size_t along_ = 0;  // index of the path cell nearest the robot
  int turn_sign_ = 0;
  double hit_distance_ = 0.0;
  double stall_x_ = 0.0, stall_y_ = 0.0, stall_t_ = 0.0;
};

}  // namespace fzm::navigator
