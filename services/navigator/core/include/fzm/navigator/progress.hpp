#pragma once
/// @file
/// Stuck detection: no progress towards the goal over a window of simulated
/// time. O(1) per step, no history kept: progress is the best distance so
/// far improving by at least min_progress_m; the window restarts each time
/// it does.

#include "fzm/navigator/params.hpp"

namespace fzm::navigator {

class ProgressMonitor {
 public:
  explicit ProgressMonitor(const StuckParams& params) : params_(params) {}

  /// Starts watching afresh (new goal, end of an escape).
  void reset(double time_s, double distance_m) noexcept {
    anchor_time_s_ = time_s;
    anchor_distance_m_ = distance_m;
  }

  /// Feeds one step; true when there has been no progress for the window.
  bool update(double time_s, double distance_m) noexcept {
    if (distance_m <= anchor_distance_m_ - params_.min_progress_m) reset(time_s, distance_m);
    return time_s - anchor_time_s_ >= params_.window_s;
  }

  double anchor_distance_m() const noexcept { return anchor_distance_m_; }
  double anchor_time_s() const noexcept { return anchor_time_s_; }

 private:
  StuckParams params_;
  double anchor_time_s_ = 0.0;
  double anchor_distance_m_ = 0.0;
};

}  // namespace fzm::navigator
