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
///
/// A search (distance transform of the whole window and A*) takes 1-2 ms,
/// twenty times a whole step; escape.plan.background runs it on a worker
/// thread, so that the step that asks for it does not wait: the next step
/// takes it up (waited for under a lockstep clock, so that runs repeat).

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "fzm/navigator/behavior.hpp"
#include "fzm/navigator/grid_planner.hpp"
#include "fzm/navigator/occupancy_memory.hpp"

namespace fzm::navigator {

/// The map and the search costs the "plan" escape builds from the
/// navigator's parameters (escape.plan.*, footprint_radius_m); the
/// benchmarks use the same.
OccupancyParams occupancy_params(const NavigatorParams& params);
PlanCosts plan_costs(const NavigatorParams& params);

/// Where a moving track was over the last clear_trail_s (planned_escape.cpp).
struct Trail {
  Eigen::Vector2d position = Eigen::Vector2d::Zero(), velocity = Eigen::Vector2d::Zero();
};

/// One search and what it saw: the path in world cells (the window may have
/// moved by the time it is used) and the clearances it was planned on.
struct EscapeSearch {
  std::uint64_t id = 0;  ///< 1, 2, ... in the order asked; 0: none yet
  PlanResult result = PlanResult::kNone;
  std::vector<WorldCell> path;  ///< start first
  /// A worker's search: OccupancyMemory::clearance() of its window, window
  /// order (a search in the step reads the escape's map instead).
  std::vector<float> clearance;
  std::uint64_t moves = 0;  ///< OccupancyMemory::moves() of that window
};

/// Searches on a worker thread (escape.plan.background): its own copy of the
/// map, fed the same scans in the same order, so that a search asked after
/// step k's scan sees exactly the map the step saw (planned_escape.cpp).
class EscapeSearchWorker;

class PlannedEscape final : public Behavior {
 public:
  explicit PlannedEscape(const BehaviorContext& context);
  ~PlannedEscape() override;
  PlannedEscape(const PlannedEscape&) = delete;
  PlannedEscape& operator=(const PlannedEscape&) = delete;

  std::string_view type() const noexcept override { return "plan"; }
  void observe(const Perception& p) noexcept override;
  void activate(const Perception& p) noexcept override;
  Motion compute(const Perception& p) noexcept override;
  bool done(const Perception& p) const noexcept override;
  /// No way found, at the end of a path that does not reach the goal, or
  /// no headway (not stall_distance_m from where it was stall_s ago).
  bool failed(const Perception& p) const noexcept override;

  const OccupancyMemory& memory() const noexcept { return memory_; }
  /// The search in use (id 0 before the first one is taken up).
  const EscapeSearch& search() const noexcept { return search_; }
  /// Clearance of a window cell of memory() as the search in use saw it;
  /// OccupancyMemory::kFar when the window has moved since.
  float clearance(Cell c) const noexcept;
  PlanResult last_result() const noexcept { return search_.result; }
  /// Searches taken up.
  std::uint64_t plans() const noexcept { return plans_; }
  /// A background search is under way (asked, not yet taken up).
  bool searching() const noexcept { return pending_id_ != 0; }

 private:
  /// Asks for a search from here to the goal on the map as of this step
  /// (run at once without a worker; with one, queued behind this step's
  /// scan — or, while one is under way, asked again once it is taken up).
  void ask(const Perception& p) noexcept;
  /// Takes up the search under way when it is due: at once if ready, or
  /// waited for unless the clock is live (p.realtime).
  void take_up(const Perception& p) noexcept;
  /// The search in use was asked during this activation.
  bool current() const noexcept { return search_.id != 0 && search_.id >= activation_floor_; }
  bool path_blocked(std::size_t from) const noexcept;
  /// The map's straight line from (x, y) to the goal keeps `clearance_m`
  /// from every known obstacle (up to the window's edge).
  bool line_clear(double x, double y, double gx, double gy, double clearance_m) const noexcept;

  EscapeParams params_;
  double clear_radius_m_ = 0.0, clear_trail_s_ = 0.0;
  double footprint_m_;
  PlanCosts costs_;
  OccupancyMemory memory_;
  GridPlanner planner_;                         // without a worker
  std::unique_ptr<EscapeSearchWorker> worker_;  // escape.plan.background
  std::vector<Trail> trails_;                   // this step's moving tracks
  EscapeSearch search_;
  std::uint64_t plans_ = 0;
  std::uint64_t next_id_ = 0, pending_id_ = 0, activation_floor_ = 1;
  std::uint64_t blocked_at_id_ = 0;  // the path in use is blocked until the search of this id
  bool ask_again_ = false;
  double asked_at_s_ = 0.0;
  std::uint64_t asked_moves_ = 0;
  std::size_t along_ = 0;  // index of the path cell nearest the robot
  int turn_sign_ = 0;
  double hit_distance_ = 0.0;
  double stall_x_ = 0.0, stall_y_ = 0.0, stall_t_ = 0.0;
};

}  // namespace fzm::navigator
