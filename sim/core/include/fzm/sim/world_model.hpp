#pragma once
// The geometric model of the world while it runs: every body (walls, doors,
// static and moving obstacles, robots) with its FCL object in a dynamic AABB
// tree (the broad phase), and an OctoMap of the bodies that never move, for
// the range sensors. Bodies that move or change at run time (moving
// obstacles, closed doors, obstacles added or moved while running, robots)
// stay out of the OctoMap and are intersected analytically, so a ring sees
// both. No DDS here; not thread-safe (the simulation steps it from one thread).

#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <stop_token>
#include <string>
#include <vector>

#include "fzm/geometry/geometry.hpp"
#include "fzm/sim/world.hpp"

namespace octomap {
class OcTree;
}

namespace fzm::sim {

// Two bodies closer than this count as touching (m).
inline constexpr double kContactTolerance_m = 1e-4;

// build_octree() refused: the static bodies would cost more than kMaxOctreeCost.
class OctreeTooLarge : public std::length_error {
 public:
  using std::length_error::length_error;
};

enum class BodyKind { kWall, kDoor, kObstacle, kMovingObstacle, kRobot };

struct Body {
  std::string name;  // "wall/w3.1", "gateway/D7", "obstacle/box1", "robot/r1"
  BodyKind kind = BodyKind::kObstacle;
  Shape shape;
  Pose2 pose;
  Vec2 velocity;                 // world frame, for the world topic
  bool static_geometry = false;  // in the OctoMap (never moves)
};

struct Contact {
  std::string body;   // the other body's name
  double distance_m;  // signed: <= 0 when penetrating
  Vec2 position;      // world frame, between the nearest points
};

// The nearest obstacle on each side of one arm link, inside its scan area
// (chapter §3.2): left (CCW side) negative, right positive.
struct LinkScan {
  bool left_detected = false;
  double left_m = 0.0;  // <= 0; -horizon when not detected
  bool right_detected = false;
  double right_m = 0.0;  // >= 0; +horizon when not detected
  std::string left_body;
  std::string right_body;
  std::vector<Contact> contacts;  // bodies touching the link
};

class WorldModel {
 public:
  // `octree_top_m`: the OctoMap holds static geometry from the floor up to
  // this height (the highest sensor plus a voxel); 0 builds no OctoMap.
  WorldModel(double resolution_m, double octree_top_m);
  ~WorldModel();
  WorldModel(const WorldModel&) = delete;
  WorldModel& operator=(const WorldModel&) = delete;

  // Adds a body; throws std::invalid_argument if the name exists. Static
  // geometry added after build_octree() marks the OctoMap stale.
  void add(Body body);
  // False when no such body.
  bool remove(const std::string& name);
  // Moves a body (a static one leaves the OctoMap and becomes dynamic).
  bool move(const std::string& name, const Pose2& pose, Vec2 velocity = {});
  const Body* find(const std::string& name) const;
  // Bodies in insertion order.
  std::vector<const Body*> bodies() const;
  std::size_t size() const { return order_.size(); }

  // (Re)builds the OctoMap from the static bodies, if stale. Bounded: throws
  // OctreeTooLarge, before any work, when octree_cost() exceeds
  // kMaxOctreeCost. Cancellable: returns false (the OctoMap still stale, to
  // be built by a later call) as soon as `stop` is requested; true otherwise.
  bool build_octree(std::stop_token stop = {});
  // What building the OctoMap of the current static bodies would cost
  // (sim::octree_cost summed, saturating).
  std::uint64_t octree_cost() const;
  const octomap::OcTree* octree() const { return octree_.get(); }
  std::size_t octree_leaves() const;

  // One beam: from `origin` at height `z_m`, direction `angle` (world), up
  // to `max_range_m`. +inf when nothing is hit. Bodies named in `ignore`
  // (a robot's own body) are not seen.
  double cast(Vec2 origin, double z_m, double angle, double max_range_m,
              const std::string& ignore = {}) const;
  // A ring of beams, all from one robot: like cast() for each angle, with
  // the dynamic bodies out of range culled once for the whole ring.
  void cast_ring(Vec2 centre, double ring_radius_m, double z_m, double heading,
                 const std::vector<double>& angles, double max_range_m, const std::string& ignore,
                 std::vector<double>& out) const;

  // Bodies touching the body `name` (a robot), by FCL signed distance
  // after the broad phase; empty when there is no such body.
  std::vector<Contact> contacts(const std::string& name) const;
  // The scan area of one arm link from a to b (capsule of `radius_m` at
  // height `z_m`), out to `horizon_m`; contacts are the bodies touching it.
  LinkScan link_scan(Vec2 a, Vec2 b, double radius_m, double z_m, double horizon_m) const;

 private:
  struct Entry;
  void rebuild_dynamic_list();

  double resolution_m_;
  double octree_top_m_;
  std::map<std::string, std::unique_ptr<Entry>, std::less<>> entries_;
  std::vector<Entry*> order_;
  std::vector<Entry*> dynamic_;  // not in the OctoMap: intersected analytically
  struct Fcl;
  std::unique_ptr<Fcl> fcl_;
  std::unique_ptr<octomap::OcTree> octree_;
  bool octree_stale_ = true;
};

}  // namespace fzm::sim
