#pragma once
// The simulated robots: an omnidirectional mobile platform (Robuter III-like)
// driven by the navigator's per-iteration steering and speed changes, and a
// planar SCARA arm (Adept One-like) driven by one motor command per joint
// through a first-order motor model. Commands are validated here: a refused
// command is counted and never integrated.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fzm/geometry/geometry.hpp"
#include "fzm/sim/world.hpp"

namespace fzm::sim {

// Longest validity a command may claim (s).
inline constexpr double kMaxCommandValidity_s = 60.0;

struct DriveInput {
  std::uint64_t step = 0;
  double delta_heading_rad = 0.0;
  double delta_speed_mps = 0.0;
  double valid_for_s = 0.0;
};

struct JointInput {
  std::uint64_t step = 0;
  std::vector<double> motor_command;  // tau_j in [-1, 1], positive CCW
  double valid_for_s = 0.0;
};

// Why a command is refused, or nullopt when it is acceptable.
std::optional<std::string> check_drive(const RobotSpec& spec, const DriveInput& cmd);
std::optional<std::string> check_joint(const ArmSpec& spec, const JointInput& cmd);

class MobileRobot {
 public:
  explicit MobileRobot(const RobotSpec& spec);
  const RobotSpec& spec() const { return spec_; }
  const Pose2& pose() const { return pose_; }
  double speed() const { return speed_; }
  double path_length() const { return path_length_; }
  std::uint32_t refused() const { return refused_; }
  std::uint32_t collisions() const { return collisions_; }
  void add_collision() { ++collisions_; }

  // Takes a command received at simulated time `now_s`; false (and counted)
  // when refused. An accepted command is applied at the next integrate().
  bool command(const DriveInput& cmd, double now_s);
  // Advances dt from now_s: a fresh command changes heading and speed within
  // the turn-rate and acceleration limits; without one the heading and
  // speed hold while the last command is valid, then the robot brakes at
  // its maximum deceleration to a stop.
  void integrate(double now_s, double dt_s);
  void set_pose(const Pose2& pose) { pose_ = pose; }

 private:
  RobotSpec spec_;
  Pose2 pose_;
  double speed_ = 0.0;
  double path_length_ = 0.0;
  std::optional<DriveInput> pending_;
  double valid_until_s_ = -1.0;
  std::uint32_t refused_ = 0;
  std::uint32_t collisions_ = 0;
};

class Arm {
 public:
  explicit Arm(const ArmSpec& spec);
  const ArmSpec& spec() const { return spec_; }
  const std::vector<double>& position() const { return q_; }
  const std::vector<double>& velocity() const { return qd_; }
  const std::vector<double>& motor_command() const { return tau_; }
  std::uint32_t refused() const { return refused_; }
  std::uint32_t collisions() const { return collisions_; }
  void add_collision() { ++collisions_; }

  bool command(const JointInput& cmd, double now_s);
  // Motor model per joint j: the joint speed follows tau_j * max speed_j
  // with a first-order lag (time constant T): w += (tau w_max - w)(1 - e^(-dt/T));
  // theta += w dt, stopped at the joint limits. tau holds while the last
  // command is valid, then drops to 0.
  void integrate(double now_s, double dt_s);
  void set_position(const std::vector<double>& q) { q_ = q; }
  // The joint positions in the world: base, then the end of each link.
  std::vector<Vec2> joint_points() const;

 private:
  ArmSpec spec_;
  std::vector<double> q_, qd_, tau_;
  double valid_until_s_ = -1.0;
  std::uint32_t refused_ = 0;
  std::uint32_t collisions_ = 0;
};

}  // namespace fzm::sim
