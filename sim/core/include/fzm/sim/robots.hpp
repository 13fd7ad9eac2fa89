#pragma once
// The simulated robots: a mobile platform (omnidirectional, Robuter III-like,
// or a differential-drive unicycle) driven by the navigator's per-iteration
// steering and speed changes, and a
// planar SCARA arm (Adept One-like) driven by one motor command per joint
// through a first-order motor model. Commands are validated here: a refused
// command is counted and never integrated.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fzm/geometry/geometry.hpp"
#include "fzm/sim/world.hpp"

namespace fzm::sim {

// Longest validity a command may claim (s).
inline constexpr double kMaxCommandValidity_s = 60.0;
// An omni platform whose velocity after a step is below this (m/s) is at
// rest: speed exactly 0 and the direction of travel as commanded.
inline constexpr double kOmniRestSpeed_mps = 1e-9;
// A timed-out arm's joint speed below this (rad/s) is set to exactly 0.
inline constexpr double kJointRestThreshold_radps = 1e-3;

// What the driver's safe stop did (docs/sim.md, "Safe stop"): published on
// fzm/system/safety_event by fzm-sim.
enum class SafetyKind {
  kCommandTimeout,  // no command for the command timeout: emergency braking begins
  kAtRest,          // after a timeout: speed (every joint speed) exactly 0
  kResumed,         // a command arrived after a timeout
};
const char* to_string(SafetyKind kind);

struct SafetyTransition {
  SafetyKind kind = SafetyKind::kCommandTimeout;
  double speed = 0.0;            // at the transition: m/s (robot), max |joint speed| rad/s (arm)
  double distance_m = 0.0;       // robot: driven since its last command was applied
  double since_command_s = 0.0;  // simulated time since its last command was received
  std::string reason;            // e.g. "no command for 0.10 s", "lockstep step timeout"
};

// The command-timeout state machine both drivers share: when a command was
// received, whether the sim-time timeout applies, whether it has fired, and
// the transitions not yet taken.
class CommandWatch {
 public:
  explicit CommandWatch(double timeout_s) : timeout_s_(timeout_s) {}
  // The sim-time timeout is off for a controller the lockstep barrier awaits.
  void set_timeout_enabled(bool enabled) { enabled_ = enabled; }
  bool timeout_enabled() const { return enabled_; }
  double timeout_s() const { return timeout_s_; }
  void set_timeout_s(double timeout_s) { timeout_s_ = timeout_s; }
  void received(double now_s) {
    last_s_ = now_s;
    commanded_ = true;
    fresh_ = true;
  }
  // The lockstep barrier advanced this step without the command: timed out now.
  void expire(std::string reason) { expire_reason_ = std::move(reason); }
  // At integrate(now): a fresh command resumes; else whether the driver is
  // (now) timed out. Records the transitions.
  bool update(double now_s, double speed, double distance_m);
  // After the integration: reports the first rest after a timeout.
  void settled(double now_s, double speed, double distance_m);
  bool timed_out() const { return timed_out_; }
  bool has_transitions() const { return !transitions_.empty(); }
  std::vector<SafetyTransition> take() { return std::exchange(transitions_, {}); }

 private:
  double timeout_s_;
  bool enabled_ = true;
  bool commanded_ = false;
  bool fresh_ = false;
  double last_s_ = 0.0;
  bool timed_out_ = false;
  bool rest_reported_ = false;
  std::string expire_reason_;
  std::vector<SafetyTransition> transitions_;
};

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
  // the robot's limits (unicycle: turn rate and acceleration, each on its
  // own; omni: the velocity vector moves toward the commanded one by at most
  // max_accel * dt, docs/sim.md "Mobile robot"); without one the heading and
  // speed hold while the last command is valid, then the robot brakes at
  // its maximum deceleration to a stop. Once the last command is older than
  // the command timeout (which caps its validity: the hold lasts
  // min(valid_for_s, command_timeout_s)) it brakes at emergency_decel_mps2.
  void integrate(double now_s, double dt_s);
  void set_pose(const Pose2& pose) { pose_ = pose; }
  CommandWatch& watch() { return watch_; }
  const CommandWatch& watch() const { return watch_; }

 private:
  void steer_omni(const DriveInput& cmd, double max_dv);

  RobotSpec spec_;
  Pose2 pose_;
  double speed_ = 0.0;
  double path_length_ = 0.0;
  std::optional<DriveInput> pending_;
  double valid_until_s_ = -1.0;
  double path_at_command_ = 0.0;  // path_length_ when the last command was applied
  std::uint32_t refused_ = 0;
  std::uint32_t collisions_ = 0;
  CommandWatch watch_;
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
  // command is valid, then drops to 0. Past the command timeout tau is 0
  // and each joint also brakes at emergency_decel_radps2 (whichever slows
  // it more); below kJointRestThreshold_radps its speed is exactly 0.
  void integrate(double now_s, double dt_s);
  CommandWatch& watch() { return watch_; }
  const CommandWatch& watch() const { return watch_; }
  void set_position(const std::vector<double>& q) { q_ = q; }
  // The joint positions in the world: base, then the end of each link.
  std::vector<Vec2> joint_points() const;

 private:
  ArmSpec spec_;
  std::vector<double> q_, qd_, tau_;
  double valid_until_s_ = -1.0;
  std::uint32_t refused_ = 0;
  std::uint32_t collisions_ = 0;
  CommandWatch watch_;
};

}  // namespace fzm::sim
