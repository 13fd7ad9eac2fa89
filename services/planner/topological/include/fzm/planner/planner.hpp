#pragma once
// The topological level (chapter §4.3): Dijkstra over gateway sides, and the
// route expressed as a plan in the chapter's vocabulary.
//
// Graph: one vertex per gateway side (gateway g, side s -> vertex 2g+s), plus
// the start and goal of the query. Inside a sector every pair of its vertices
// is joined by an edge costed from that sector's own geometry (in its own
// frame, so frames need not agree globally); the two sides of an open gateway
// are joined by a crossing edge. Blocked gateways lose their crossing edge.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "fzm/geometry/pose2.hpp"
#include "fzm/planner/map.hpp"

namespace fzm::planner {

enum class Action { kFollowCorridor, kTraverseJunction, kTraverseRoom, kGetCloseTo, kCross };

/// The chapter's spelling: follow-corridor, traverse-junction, traverse-room, get-close-to, cross.
std::string_view to_string(Action action);

/// The state of one step of a plan, as the geometric level reports it
/// (fzm/mission/step_status). Mirrors fzm::msg::StepState (same order).
enum class StepState { kActive, kDone, kBlocked, kFailed };
std::string_view to_string(StepState state);

/// fzm/mission/step_status: what the geometric level reports of a step and
/// the topological level reads (one type for both ends of the topic).
struct StepReport {
  std::uint32_t request_id = 0;
  std::uint32_t revision = 0;
  std::uint32_t step_index = 0;
  StepState state = StepState::kActive;
  std::string blocked_gateway;
  std::string reason;
  std::string sector;  ///< the sector the robot is in
  Pose2 pose;          ///< the robot's pose in that sector's frame
  /// The plan's epoch (its topological instance, docs/planner.md "Epochs"):
  /// with request_id and revision it names the plan the report is about.
  std::uint64_t epoch = 0;
  /// STEP_BLOCKED by an obstacle standing in `blocked_gateway` (a tracked
  /// obstacle that may leave), not by a closed door. On the wire the reason
  /// begins with obstacle_reason_prefix(blocked_gateway) (docs/planner.md, "Blocked").
  bool obstacle = false;
};

/// "obstacle in D5": how a STEP_BLOCKED's reason begins when an obstacle,
/// not a closed door, blocks the gateway (StepStatus has no field for it).
inline std::string obstacle_reason_prefix(std::string_view gateway) {
  return "obstacle in " + std::string(gateway);
}

struct PlanStep {
  Action action = Action::kTraverseRoom;
  std::string object;      ///< sector, gateway or goal id ("desk", "C1", "C1@2.5,1")
  std::size_t sector = 0;  ///< the sector the step runs in (index into the map's sectors)
  Pose2 target;            ///< where the step ends, in that sector's frame
  double cost_m = 0.0;     ///< the route cost this step accounts for; the steps sum to the total
};

struct Plan {
  std::vector<PlanStep> steps;
  double total_cost_m = 0.0;
  std::vector<std::string> blocked_gateways;  ///< excluded from this plan (closed in the map or requested)
};

/// The chapter's verbs (§5.3). The plan's steps carry one of the five
/// actions above (idl/mission.idl's PlanAction); the verb refines a sector
/// step from its neighbours in the plan, so every reader of a plan (the
/// planner's log, `fzm plan`, a test watching fzm/mission/plan) derives the
/// same one (docs/planner.md, "The chapter's verbs"):
///   a corridor is *followed* when the step before or after it is a junction's
///   (entered or left at a junction) and *traversed* otherwise (door to door);
///   a junction is *reversed* when it is entered through a door and
///   *traversed* otherwise (from a corridor, or from the start).
enum class Verb {
  kFollowCorridor,
  kTraverseCorridor,
  kTraverseJunction,
  kReverseJunction,
  kTraverseRoom,
  kGetCloseTo,
  kCross
};

/// follow-corridor, traverse-corridor, traverse-junction, reverse-junction, traverse-room, get-close-to,
/// cross.
std::string_view to_string(Verb verb);

/// One verb per step of `steps` (a plan's, in order).
std::vector<Verb> chapter_verbs(const std::vector<PlanStep>& steps);

/// The plan told as the chapter tells its four plans, for example
/// "first traverse room R1 up to door D1, get-close-to door D1, then cross it, ..., and finally get-close-to
/// the bookcase." (docs/planner.md, "The plan in the chapter's words"). `map` names the sectors' kinds and
/// the goal's furniture.
std::string plan_prose(const std::vector<PlanStep>& steps, const TopologicalMap& map);

/// A resolved start or goal.
struct Location {
  std::string id;  ///< how plan steps name it
  std::size_t sector = 0;
  Pose2 pose;  ///< sector frame
};

struct PlanError {
  enum class Code { kUnknownLocation, kUnknownGateway, kNoRoute };
  Code code;
  std::string message;
};

/// A value or the reason there is none (C++20 has no std::expected).
template <class T>
class Result {
 public:
  Result(T value) : v_(std::move(value)) {}          // NOLINT(google-explicit-constructor)
  Result(PlanError error) : v_(std::move(error)) {}  // NOLINT(google-explicit-constructor)
  bool ok() const { return std::holds_alternative<T>(v_); }
  explicit operator bool() const { return ok(); }
  const T& value() const { return std::get<T>(v_); }
  T& value() { return std::get<T>(v_); }
  const PlanError& error() const { return std::get<PlanError>(v_); }

 private:
  std::variant<T, PlanError> v_;
};

/// Resolves a request string:
///   "PLACE" or "SECTOR/PLACE"          a named place ("desk", "R2/desk");
///   "SECTOR"                           the sector's default_place, else its outline's centroid;
///   "SECTOR@x,y" or "SECTOR@x,y,deg"   a pose in the sector's frame (metres, degrees), inside its outline.
Result<Location> resolve_location(const TopologicalMap& map, std::string_view request);

/// A pose in a sector's frame given directly (the navigation request's has_pose case).
Result<Location> pose_location(const TopologicalMap& map, std::string_view sector, const Pose2& pose);

/// Edge costs: the seam for other cost models (time, risk, door penalties).
class EdgeCostModel {
 public:
  virtual ~EdgeCostModel() = default;
  /// Cost of moving from a to b inside sector s (both in s's frame).
  virtual double in_sector(const Sector& s, Vec2 a, Vec2 b) const = 0;
  /// Cost of passing gateway g from one side to the other.
  virtual double crossing(const Gateway& g) const = 0;
};

/// Straight-line distance inside a sector; a fixed extra cost per door crossed.
class EuclideanCost final : public EdgeCostModel {
 public:
  explicit EuclideanCost(double door_penalty_m = 0.0);
  double in_sector(const Sector&, Vec2 a, Vec2 b) const override { return distance(a, b); }
  double crossing(const Gateway& g) const override {
    return g.kind == GatewayKind::kDoor ? door_penalty_m_ : 0.0;
  }

 private:
  double door_penalty_m_;
};

/// Where the plan's step targets go (metres). Validated by the planner's constructor.
struct PlanGeometry {
  double approach_m = 1.0;  ///< a sector step ends this far in front of the exit door / the goal
  double close_m = 0.5;     ///< get-close-to a door ends this far in front of it
  double clear_m = 0.6;     ///< cross ends this far past the door, in the next sector
};

class TopologicalPlanner {
 public:
  /// Throws std::invalid_argument on a negative geometry parameter.
  explicit TopologicalPlanner(std::shared_ptr<const TopologicalMap> map, PlanGeometry geometry = {},
                              std::shared_ptr<const EdgeCostModel> costs = std::make_shared<EuclideanCost>());

  const TopologicalMap& map() const { return *map_; }

  /// Plans from `from` to `to`, excluding the gateways closed in the map and
  /// those named in `blocked`. Fails with kNoRoute, saying why (the sectors
  /// are not connected at all, or only through blocked gateways, named).
  Result<Plan> plan(const Location& from, const Location& to,
                    const std::vector<std::string>& blocked = {}) const;

  /// Same, resolving request strings first (resolve_location).
  Result<Plan> plan(std::string_view from, std::string_view to,
                    const std::vector<std::string>& blocked = {}) const;

 private:
  struct Route {
    std::vector<std::uint32_t> vertices;  // start, gateway sides..., goal
    std::vector<double> costs;            // per edge
    double total = 0.0;
  };
  std::optional<Route> search(const Location& from, const Location& to,
                              const std::vector<bool>& closed) const;
  Plan build_plan(const Route& route, const Location& from, const Location& to) const;

  std::shared_ptr<const TopologicalMap> map_;
  PlanGeometry geometry_;
  std::shared_ptr<const EdgeCostModel> costs_;
};

}  // namespace fzm::planner
