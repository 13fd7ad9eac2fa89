#include "convert.hpp"

namespace fzm::sim::convert {

msg::ShapeKind to_msg(ShapeKind k) {
  switch (k) {
    case ShapeKind::kBox:
      return msg::SHAPE_BOX;
    case ShapeKind::kCylinder:
      return msg::SHAPE_CYLINDER;
    case ShapeKind::kPolygon:
      return msg::SHAPE_POLYGON;
  }
  return msg::SHAPE_BOX;
}

msg::LocalGoal to_msg(const RobotGoal& g) {
  msg::LocalGoal m;
  m.robot_id(g.robot_id);
  m.goal_id(1);
  m.position().x_m(g.position.x);
  m.position().y_m(g.position.y);
  m.tolerance_m(g.tolerance_m);
  m.max_speed_mps(g.max_speed_mps);
  m.stop_at_goal(g.stop_at_goal);
  m.active(true);
  return m;
}

msg::ArmTarget to_msg(const ArmGoal& g) {
  msg::ArmTarget m;
  m.arm_id(g.arm_id);
  m.target_id(1);
  m.joint_target_rad(g.joints_rad);
  m.tolerance_rad(g.tolerance_rad);
  return m;
}

msg::NavigationRequest to_msg(const MissionGoal& g) {
  msg::NavigationRequest m;
  m.robot_id(g.robot_id);
  m.request_id(1);
  m.goal_place(g.place);
  m.has_pose(false);
  m.cancel(false);
  return m;
}

msg::MobileState mobile_state(const MobileRobot& r, std::uint64_t k, std::int64_t t) {
  msg::MobileState s;
  s.robot_id(r.spec().id);
  s.step(k);
  s.stamp_ns(t);
  s.pose(to_msg(r.pose()));
  s.speed_mps(r.speed());
  s.collisions(r.collisions());
  s.refused_commands(r.refused());
  return s;
}

msg::RangeScan range_scan(const std::string& robot_id, const RangeScanData& scan, std::uint64_t k,
                          std::int64_t t) {
  msg::RangeScan m;
  m.robot_id(robot_id);
  m.step(k);
  m.stamp_ns(t);
  m.angle_min_rad(static_cast<float>(scan.angle_min_rad));
  m.angle_increment_rad(static_cast<float>(scan.angle_increment_rad));
  m.range_min_m(static_cast<float>(scan.range_min_m));
  m.range_max_m(static_cast<float>(scan.range_max_m));
  m.ranges_m().resize(scan.ranges_m.size());
  for (std::size_t b = 0; b < scan.ranges_m.size(); ++b)
    m.ranges_m()[b] = static_cast<float>(scan.ranges_m[b]);
  return m;
}

msg::ArmState arm_state(const Arm& a, std::uint64_t k, std::int64_t t) {
  msg::ArmState s;
  s.arm_id(a.spec().id);
  s.step(k);
  s.stamp_ns(t);
  s.joint_position_rad(a.position());
  s.joint_velocity_radps(a.velocity());
  s.collisions(a.collisions());
  s.refused_commands(a.refused());
  return s;
}

msg::LinkProximity link_proximity(const Arm& a, const std::vector<LinkScan>& links, std::uint64_t k,
                                  std::int64_t t) {
  msg::LinkProximity p;
  p.arm_id(a.spec().id);
  p.step(k);
  p.stamp_ns(t);
  p.horizon_m(a.spec().scan_horizon_m);
  for (const auto& l : links) {
    msg::LinkDistance d;
    d.left_detected(l.left_detected);
    d.left_m(l.left_m);
    d.right_detected(l.right_detected);
    d.right_m(l.right_m);
    p.links().push_back(d);
  }
  return p;
}

msg::Obstacle to_msg(const Body& b) {
  msg::Obstacle o;
  o.id(b.name);
  o.shape(to_msg(b.shape.kind));
  o.pose(to_msg(b.pose));
  o.size_x_m(b.shape.size_x_m);
  o.size_y_m(b.shape.size_y_m);
  o.radius_m(b.shape.radius_m);
  o.height_m(b.shape.height_m);
  for (const auto& p : b.shape.polygon) o.polygon().push_back(to_msg(p));
  o.moving(b.kind == BodyKind::kMovingObstacle);
  o.vx_mps(b.velocity.x);
  o.vy_mps(b.velocity.y);
  return o;
}

msg::GatewayState to_msg(const Gateway& g) {
  msg::GatewayState s;
  s.id(g.id);
  s.kind(g.kind == GatewayKind::kDoor ? msg::GATEWAY_DOOR : msg::GATEWAY_OPENING);
  s.pose(to_msg({g.centre.x, g.centre.y, g.wall_direction}));
  s.width_m(g.width_m);
  s.open(g.open);
  return s;
}

msg::CollisionEvent to_msg(const CollisionEventData& e) {
  msg::CollisionEvent m;
  m.step(e.step);
  m.stamp_ns(e.stamp_ns);
  m.body_a(e.body_a);
  m.body_b(e.body_b);
  m.position().x_m(e.position.x);
  m.position().y_m(e.position.y);
  m.penetration_m(e.penetration_m);
  m.total_count(e.total_count);
  return m;
}

msg::SafetyEvent to_msg(const SafetyEventData& e, std::int64_t wall_ns) {
  msg::SafetyEvent m;
  m.source("fzm-sim");
  m.subject(e.subject);
  switch (e.transition.kind) {
    case SafetyKind::kCommandTimeout:
      m.kind(msg::SAFETY_COMMAND_TIMEOUT);
      break;
    case SafetyKind::kAtRest:
      m.kind(msg::SAFETY_AT_REST);
      break;
    case SafetyKind::kResumed:
      m.kind(msg::SAFETY_COMMAND_RESUMED);
      break;
  }
  m.step(e.step);
  m.stamp_ns(e.stamp_ns);
  m.wall_ns(wall_ns);
  m.speed(e.transition.speed);
  m.distance_m(e.transition.distance_m);
  m.since_s(e.transition.since_command_s);
  m.reason(e.transition.reason.substr(0, 256));
  return m;
}

std::optional<WorldChange> from_msg(const msg::WorldCommand& c, std::string& error) {
  const std::string& id = c.target_id();
  switch (c.kind()) {
    case msg::WORLD_OPEN_GATEWAY:
      return OpenGateway{id};
    case msg::WORLD_CLOSE_GATEWAY:
      return CloseGateway{id};
    case msg::WORLD_REMOVE_OBSTACLE:
      return RemoveObstacle{id};
    case msg::WORLD_MOVE_OBSTACLE: {
      const auto& p = c.body().pose();
      return MoveObstacle{id.empty() ? c.body().id() : id, {p.x_m(), p.y_m(), p.theta_rad()}};
    }
    case msg::WORLD_ADD_OBSTACLE: {
      const auto& b = c.body();
      Obstacle o;
      o.id = b.id().empty() ? id : b.id();
      o.pose = {b.pose().x_m(), b.pose().y_m(), b.pose().theta_rad()};
      o.shape.height_m = b.height_m();
      switch (b.shape()) {
        case msg::SHAPE_BOX:
          o.shape.kind = ShapeKind::kBox;
          o.shape.size_x_m = b.size_x_m();
          o.shape.size_y_m = b.size_y_m();
          break;
        case msg::SHAPE_CYLINDER:
          o.shape.kind = ShapeKind::kCylinder;
          o.shape.radius_m = b.radius_m();
          break;
        case msg::SHAPE_POLYGON:
          o.shape.kind = ShapeKind::kPolygon;
          for (const auto& p : b.polygon()) o.shape.polygon.push_back({p.x_m(), p.y_m()});
          break;
        default:
          error = "unknown shape kind";
          return std::nullopt;
      }
      return AddObstacle{o};
    }
    default:
      break;
  }
  error = "unknown world command kind " + std::to_string(static_cast<int>(c.kind()));
  return std::nullopt;
}

DriveInput from_msg(const msg::DriveCommand& c) {
  return {c.step(), c.delta_heading_rad(), c.delta_speed_mps(), c.valid_for_s()};
}

JointInput from_msg(const msg::JointCommand& c) {
  return {c.step(), std::vector<double>(c.motor_command().begin(), c.motor_command().end()), c.valid_for_s()};
}

}  // namespace fzm::sim::convert
