#pragma once
// Conversions between the simulator's types (fzm_sim_core) and the messages
// of the contract (idl/): pure functions, no DDS entity. Private to
// fzm_sim_node; the topics they go on: docs/sim.md.

#include <cstdint>
#include <optional>
#include <string>

#include "fzm/dds/geometry_msg.hpp"
#include "fzm/msg/arm.h"
#include "fzm/msg/common.h"
#include "fzm/msg/mission.h"
#include "fzm/msg/mobile.h"
#include "fzm/msg/sim.h"
#include "fzm/msg/system.h"
#include "fzm/sim/simulation.hpp"

namespace fzm::sim::convert {

// ---------------------------------------------------------- sim -> message

using ::fzm::dds::to_msg;  // Pose2D, Point2D: fzm/dds/geometry_msg.hpp
msg::ShapeKind to_msg(ShapeKind k);

// The scenario's goals, published once as scenario director (id 1).
msg::LocalGoal to_msg(const RobotGoal& g);
msg::ArmTarget to_msg(const ArmGoal& g);
msg::NavigationRequest to_msg(const MissionGoal& g);

// Step k's samples, stamped k and sim time t.
msg::MobileState mobile_state(const MobileRobot& r, std::uint64_t k, std::int64_t t);
msg::RangeScan range_scan(const std::string& robot_id, const RangeScanData& scan, std::uint64_t k,
                          std::int64_t t);
msg::ArmState arm_state(const Arm& a, std::uint64_t k, std::int64_t t);
msg::LinkProximity link_proximity(const Arm& a, const std::vector<LinkScan>& links, std::uint64_t k,
                                  std::int64_t t);

// A body of the world model other than a robot, and a gateway.
msg::Obstacle to_msg(const Body& b);
msg::GatewayState to_msg(const Gateway& g);
msg::CollisionEvent to_msg(const CollisionEventData& e);
// A driver's safe-stop transition, source "fzm-sim", wall time `wall_ns`.
msg::SafetyEvent to_msg(const SafetyEventData& e, std::int64_t wall_ns);

// ---------------------------------------------------------- message -> sim

// A world change, or nullopt with `error` set.
std::optional<WorldChange> from_msg(const msg::WorldCommand& c, std::string& error);
DriveInput from_msg(const msg::DriveCommand& c);
JointInput from_msg(const msg::JointCommand& c);

}  // namespace fzm::sim::convert
