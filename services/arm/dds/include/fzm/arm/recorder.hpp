#pragma once
/// @file
/// Records an arm run from the topics (ArmState, LinkProximity, ArmTarget,
/// ArmStatus, WorldObstacles, CollisionEvent) for checks and figures. Create
/// it before the simulator starts; read it any time (thread-safe copies).
///
///   fzm::arm::RunRecorder recorder(participant);
///   ... run the scenario ...
///   fzm::figures::write_png(recorder.scene("adept", geometry, "adept_a"), "adept_a.png");

#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "fzm/dds/participant.hpp"
#include "fzm/figures/arm.hpp"
#include "fzm/figures/from_msg.hpp"

namespace fzm::arm {

struct ArmRun {
  std::vector<figures::ArmFrame> frames;  ///< every ArmState received, in arrival order
  std::uint64_t proximity_samples = 0;
  /// Smallest distance between any link and any obstacle reported in
  /// LinkProximity (within the scan horizon), the step and link (1-based).
  double min_clearance_m = std::numeric_limits<double>::infinity();
  std::uint64_t min_clearance_step = 0;
  std::size_t min_clearance_link = 0;
  std::optional<std::vector<double>> target_rad;
  std::optional<msg::ArmStatus> last_status;
  /// The last status other than ARM_STOPPED: the arm's answer to the last
  /// step it was given, not the stop it sends once the simulator has gone
  /// quiet past its input deadline (which, at the end of a run, a reader
  /// may or may not have received yet).
  std::optional<msg::ArmStatus> last_answer;
  std::vector<msg::ArmMotionState> states_seen;  ///< distinct ArmStatus states, in order
  std::uint32_t collisions = 0;                  ///< CollisionEvents naming this arm
  std::vector<figures::Point> collision_points;
};

class RunRecorder {
 public:
  explicit RunRecorder(dds::Participant& participant);
  ~RunRecorder();
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;

  /// A copy of what is known about one arm so far.
  ArmRun arm(const std::string& arm_id) const;
  /// Obstacle footprints: static ones once, moving ones per world sample.
  std::vector<figures::ArmObstacle> obstacles() const;
  /// Readers matched (so the simulator's first samples are not missed).
  bool wait_for_matched(std::chrono::milliseconds timeout) const;
  /// The status reader matched a writer (fzm-arm's), on this side.
  bool wait_for_arm_status(std::chrono::milliseconds timeout) const;
  /// The figure scene of one arm drawn with `geometry` (figures::arm_geometry()
  /// of its robot description, or the scenario's).
  figures::ArmScene scene(const std::string& arm_id, const figures::ArmGeometry& geometry,
                          const std::string& title) const;

 private:
  mutable std::mutex mutex_;  // guards everything below
  std::map<std::string, ArmRun> arms_;
  std::vector<figures::ArmObstacle> obstacles_;
  std::map<std::string, bool> static_seen_;
  std::unique_ptr<dds::Reader<msg::ArmState>> state_;
  std::unique_ptr<dds::Reader<msg::LinkProximity>> proximity_;
  std::unique_ptr<dds::Reader<msg::ArmTarget>> target_;
  std::unique_ptr<dds::Reader<msg::ArmStatus>> status_;
  std::unique_ptr<dds::Reader<msg::WorldObstacles>> world_;
  std::unique_ptr<dds::Reader<msg::CollisionEvent>> collision_;
};

}  // namespace fzm::arm
