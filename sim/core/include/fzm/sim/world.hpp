#pragma once
// The world as a file describes it (docs/sim.md): sectors, walls, gateways,
// static and moving obstacles, named objects and places, mobile robots and
// arms. Plain values, validated by the loader; the simulation builds its
// OctoMap and FCL models from them.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fzm/geometry/geometry.hpp"

namespace fzm::sim {

// The plane types are the shared ones (common/geometry); named here so the
// simulator's code and its users keep writing sim::Vec2 / sim::Pose2.
using geometry::Pose2;
using geometry::Vec2;

// The physical limits every world and scenario file is checked against
// (docs/sim.md, "Limits"): a typo such as 6e6 for 6 is refused at its line
// instead of making the OctoMap build run for hours.
inline constexpr double kMaxCoordinate_m = 10000.0;  // |x| and |y| of every point and pose: 10 km
inline constexpr double kMaxLength_m = 10000.0;      // every size, width, height and range
inline constexpr double kMaxRobotRadius_m = 10.0;    // a robot's footprint
inline constexpr double kMaxSpeed_mps = 100.0;       // robots' and moving obstacles' speeds
inline constexpr double kMaxAccel_mps2 = 1000.0;
inline constexpr double kMaxTurnRate_dps = 36000.0;  // also the arms' joint speeds
inline constexpr double kMaxAngle_deg = 3600.0;      // |theta_deg| of a pose, joint angles
inline constexpr double kMaxDuration_s = 1e7;        // time limits, event times, delays (~115 days)
inline constexpr double kMinStep_s = 1e-4;           // the clock's dt_s: [0.1 ms, 1 s]
// The OctoMap of the static bodies may cost at most this many voxel visits
// (see octree_cost below); the loader refuses a world over it and
// WorldModel::build_octree throws rather than start.
inline constexpr std::uint64_t kMaxOctreeCost = 20'000'000;

enum class ShapeKind { kBox, kCylinder, kPolygon };
const char* to_string(ShapeKind kind);

// How a mobile robot's drive turns the navigator's (delta heading, delta
// speed) into motion (docs/sim.md, "Mobile robot"). The world file's
// `kinematics:` key, per robot; unset: unicycle (every world written before
// the key existed keeps its meaning).
enum class Kinematics {
  kUnicycle,  // differential drive: the direction of travel turns at most max_turn_rate_radps
  kOmni,      // omnidirectional: the velocity vector moves at most max_accel_mps2 * dt per step
};
const char* to_string(Kinematics kinematics);
// "unicycle" or "omni"; nullopt otherwise.
std::optional<Kinematics> parse_kinematics(const std::string& text);

// A prism standing on the floor (z from 0 to height_m), posed in the world.
struct Shape {
  ShapeKind kind = ShapeKind::kBox;
  double size_x_m = 0.0;      // box
  double size_y_m = 0.0;      // box
  double radius_m = 0.0;      // cylinder
  std::vector<Vec2> polygon;  // polygon: convex, CCW, in the shape's own frame
  double height_m = 1.0;
  // Radius of the circle around the pose that contains the footprint.
  double bounding_radius() const;
  // Footprint outline in the world for `pose` (box/polygon; empty for a cylinder).
  std::vector<Vec2> outline(const Pose2& pose) const;
};

struct Obstacle {
  std::string id;
  Shape shape;
  Pose2 pose;
};

// How a moving obstacle moves (docs/sim.md, "Moving obstacles"; the world
// file's `behavior:` key).
enum class MoverBehavior {
  kScripted,    // along `path` at `speed_mps` whatever is in the way (pure function of time)
  kPedestrian,  // social force (Helbing & Molnar): walks its waypoints, avoids walkers, robots, walls
  kDistracted,  // a pedestrian that does not see robots (avoids walkers and walls only)
};
const char* to_string(MoverBehavior behavior);
// "scripted", "pedestrian" or "distracted"; nullopt otherwise.
std::optional<MoverBehavior> parse_mover_behavior(const std::string& text);

// A moving obstacle. Scripted: it follows `path` (world frame) at
// `speed_mps`, starting after `start_delay_s`, standing `dwell_s[i]` seconds
// at waypoint i each time it reaches it (none when empty; waypoint 0's only
// when a loop brings it back); looping back to the first waypoint when
// `loop`, else stopping at the last one. Its heading stays `theta`.
// Pedestrian and distracted: the waypoints are its goals, in turn, at
// desired speed `speed_mps`; its motion depends on what is around it, so
// the simulation integrates it (Simulation::movers()) and position_at() is
// only its script.
struct MovingObstacle {
  std::string id;
  Shape shape;
  double theta = 0.0;
  std::vector<Vec2> path;
  double speed_mps = 0.0;
  bool loop = false;
  double start_delay_s = 0.0;
  std::vector<double> dwell_s;
  MoverBehavior behavior = MoverBehavior::kScripted;
  // Scripted position and velocity at simulated time t.
  Vec2 position_at(double t_s) const;
  Vec2 velocity_at(double t_s) const;
  double cycle_length_m() const;
  // Standing time at waypoint i (0 when dwell_s is empty).
  double dwell_at(std::size_t i) const { return i < dwell_s.size() ? dwell_s[i] : 0.0; }
};

struct Wall {
  std::string id;
  Vec2 from;
  Vec2 to;
  double thickness_m = 0.1;
  double height_m = 1.0;
};

enum class GatewayKind { kDoor, kOpening };
struct Gateway {
  std::string id;
  GatewayKind kind = GatewayKind::kDoor;
  std::vector<std::string> sectors;  // the two sectors it joins
  Vec2 centre;
  double width_m = 1.0;
  double wall_direction = 0.0;  // rad: direction of the wall it sits in
  bool open = true;             // openings are always open
};

enum class SectorKind { kRoom, kCorridor, kJunction };
struct Sector {
  std::string id;
  SectorKind kind = SectorKind::kRoom;
  Pose2 frame;                // the sector frame's pose in the world
  std::vector<Vec2> outline;  // in the sector frame
};

// A named place: where a robot goes to "get close to" something.
struct Place {
  std::string id;
  std::string sector;
  Pose2 pose;  // world frame
};

struct RangeSensorSpec {
  int count = 16;
  double fov_rad = 2.0 * 3.14159265358979323846;  // centred on the direction of travel
  double max_range_m = 5.0;
  double min_range_m = 0.02;
  double height_m = 0.3;      // above the floor
  double ring_radius_m = -1;  // beams start on this ring; < 0: the footprint radius
  double noise_std_m = 0.0;
  std::uint64_t noise_seed = 1;
};

struct RobotSpec {
  std::string id;
  Pose2 start;  // theta = direction of travel
  double start_speed_mps = 0.0;
  double radius_m = 0.35;
  double height_m = 0.6;
  double max_speed_mps = 0.8;
  double min_speed_mps = 0.0;  // < 0 allows backing up
  Kinematics kinematics = Kinematics::kUnicycle;
  // Unicycle: the limit on speed changes. Omni: the limit on the change of
  // the velocity vector (|v_k+1 - v_k| <= max_accel_mps2 * dt).
  double max_accel_mps2 = 0.8;
  double max_turn_rate_radps = 1.5;  // unicycle only; an omni platform has none
  // The robot driver's own safe stop (docs/sim.md, "Safe stop"): a robot
  // whose last command is older than command_timeout_s (simulated time)
  // brakes at emergency_decel_mps2, a limit of its own, at least the
  // nominal max_accel_mps2; its heading holds (the platform turns only
  // when commanded). In lockstep a controller the barrier awaits is timed
  // out by the barrier instead (a step that timed out without its command).
  double command_timeout_s = 0.1;
  double emergency_decel_mps2 = 2.5;
  RangeSensorSpec sensors;
};

struct ArmSpec {
  std::string id;
  Pose2 base;
  std::vector<double> links_m;  // link lengths, base outwards
  double link_radius_m = 0.03;  // links are capsules of this radius
  double link_z_m = 0.2;        // height of the links' axis above the floor
  std::vector<double> joint_min_rad;
  std::vector<double> joint_max_rad;
  std::vector<double> max_joint_speed_radps;
  double motor_time_constant_s = 0.05;  // first-order lag of the motor model
  // Safe stop as for a robot: past command_timeout_s without a command the
  // motor commands drop to 0 and each joint also brakes at
  // emergency_decel_radps2; a joint speed below kJointRestThreshold_radps
  // then snaps to exactly 0.
  double command_timeout_s = 0.1;
  double emergency_decel_radps2 = 25.1327412287183459;  // 1440 deg/s^2
  double scan_horizon_m = 0.3;
  std::vector<double> start_rad;
};

struct World {
  std::string name;
  std::string source;             // file it came from (for messages)
  double resolution_m = 0.05;     // OctoMap voxel size
  double wall_thickness_m = 0.1;  // default for walls, and the thickness of door leaves
  double wall_height_m = 1.0;
  std::vector<Sector> sectors;
  std::vector<Wall> walls;
  std::vector<Gateway> gateways;
  std::vector<Obstacle> obstacles;  // static obstacles and named objects' bodies
  std::vector<MovingObstacle> moving_obstacles;
  std::vector<Place> places;
  std::vector<RobotSpec> robots;
  std::vector<ArmSpec> arms;

  const RobotSpec* find_robot(const std::string& id) const;
  const ArmSpec* find_arm(const std::string& id) const;
  const Gateway* find_gateway(const std::string& id) const;
  const Place* find_place(const std::string& id) const;
};

// The wall pieces that remain once every gateway's gap is cut out of the
// walls it sits on (a gateway sits on a wall when its centre is within half
// the wall's thickness of the wall's line and it runs along it).
std::vector<Wall> cut_gateways(const std::vector<Wall>& walls, const std::vector<Gateway>& gateways);

// Why a shape is not acceptable (non-finite or non-positive sizes, a polygon
// that is not convex and counter-clockwise), or nullopt.
std::optional<std::string> check_shape(const Shape& shape);

// The height up to which the OctoMap holds the static bodies: the highest
// range sensor plus one voxel (0: no robot, no OctoMap).
double octree_top(const World& world);

// The axis-aligned box around a shape's footprint at `pose`.
struct Bounds2 {
  double lo_x = 0, hi_x = 0, lo_y = 0, hi_y = 0;
};
Bounds2 footprint_bounds(const Shape& shape, const Pose2& pose);

// How far from the origin the OctoMap reaches at `resolution_m`: its keys
// are 16 bits a side, so |x|, |y| < 32767 voxels (1638 m at 5 cm). A static
// body beyond it would wrap round into the wrong voxels.
double octree_reach_m(double resolution_m);
// Whether the footprint lies inside that reach (false for non-finite).
bool within_octree_reach(const Shape& shape, const Pose2& pose, double resolution_m);

// An upper bound of what one static body costs the OctoMap build at
// `resolution_m` up to `top_m`: the voxel columns of its footprint's
// bounding box, each tested once, times (1 + the layers filled). Saturates
// instead of overflowing; non-finite input gives the maximum.
std::uint64_t octree_cost(const Shape& shape, const Pose2& pose, double resolution_m, double top_m);

// A closed door's leaf: a box filling the gap, as thick as the wall it sits in.
Obstacle door_leaf(const Gateway& gateway, double thickness_m, double height_m);

}  // namespace fzm::sim
