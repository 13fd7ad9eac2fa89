#include "fzm/sim/description.hpp"

namespace fzm::sim {

msg::RobotDescription to_description(const RobotSpec& robot) {
  msg::RobotDescription d;
  d.kind(msg::ROBOT_MOBILE);
  d.id(robot.id);
  msg::MobileDescription& m = d.mobile();
  m.footprint_radius_m(robot.radius_m);
  m.height_m(robot.height_m);
  m.max_speed_mps(robot.max_speed_mps);
  m.min_speed_mps(robot.min_speed_mps);
  m.max_accel_mps2(robot.max_accel_mps2);
  // 0: no turn-rate limit of its own (an omni platform's direction of travel
  // is bounded only by max_accel_mps2 on its velocity vector; docs/sim.md).
  m.max_turn_rate_radps(robot.kinematics == Kinematics::kOmni ? 0.0 : robot.max_turn_rate_radps);
  const RangeSensorSpec& s = robot.sensors;
  msg::RangeSensorRing& ring = m.sensors();
  ring.beam_count(static_cast<std::uint32_t>(s.count));
  ring.fov_rad(s.fov_rad);
  ring.min_range_m(s.min_range_m);
  ring.max_range_m(s.max_range_m);
  // The loader resolves "< 0: the footprint" already; resolve it here too so
  // a spec built by hand is described as the simulator casts it.
  ring.ring_radius_m(s.ring_radius_m < 0.0 ? robot.radius_m : s.ring_radius_m);
  ring.height_m(s.height_m);
  ring.noise_std_m(s.noise_std_m);
  return d;
}

msg::RobotDescription to_description(const ArmSpec& arm) {
  msg::RobotDescription d;
  d.kind(msg::ROBOT_ARM);
  d.id(arm.id);
  msg::ArmDescription& a = d.arm();
  a.base().x_m(arm.base.x);
  a.base().y_m(arm.base.y);
  a.base().theta_rad(arm.base.theta);
  a.link_length_m(arm.links_m);
  a.link_radius_m(arm.link_radius_m);
  a.link_z_m(arm.link_z_m);
  a.joint_min_rad(arm.joint_min_rad);
  a.joint_max_rad(arm.joint_max_rad);
  a.max_joint_speed_radps(arm.max_joint_speed_radps);
  a.motor_time_constant_s(arm.motor_time_constant_s);
  a.scan_horizon_m(arm.scan_horizon_m);
  return d;
}

std::vector<msg::RobotDescription> descriptions(const World& world) {
  std::vector<msg::RobotDescription> out;
  for (const auto& r : world.robots) out.push_back(to_description(r));
  for (const auto& a : world.arms) out.push_back(to_description(a));
  return out;
}

void publish_descriptions(dds::Writer<msg::RobotDescription>& writer, const World& world) {
  for (const auto& d : descriptions(world)) writer.write(d);
}

}  // namespace fzm::sim
