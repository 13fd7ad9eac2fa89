#include "fzm/figures/from_msg.hpp"

#include <cmath>

namespace fzm::figures {

Shape footprint(const msg::Obstacle& o) {
  const Point centre{o.pose().x_m(), o.pose().y_m()};
  const double th = o.pose().theta_rad();
  switch (o.shape()) {
    case msg::SHAPE_CYLINDER:
      return circle(centre, o.radius_m());
    case msg::SHAPE_BOX:
      return box(centre, o.size_x_m(), o.size_y_m(), th);
    case msg::SHAPE_POLYGON:
      break;
  }
  const double c = std::cos(th), s = std::sin(th);
  Shape out;
  out.centre = centre;
  for (const auto& p : o.polygon())
    out.polygon.push_back({centre.x + c * p.x_m() - s * p.y_m(), centre.y + s * p.x_m() + c * p.y_m()});
  return out;
}

BodyKind body_kind(const std::string& id) {
  if (id.rfind("wall/", 0) == 0) return BodyKind::kWall;
  if (id.rfind("gateway/", 0) == 0) return BodyKind::kDoorLeaf;
  return BodyKind::kObstacle;
}

ArmObstacle arm_obstacle(const msg::Obstacle& o, std::uint64_t step) {
  const Shape shape = footprint(o);
  return {o.id(), step, o.moving(), shape.centre, shape.radius_m, shape.polygon};
}

ArmGeometry arm_geometry(const msg::ArmDescription& arm) {
  return {
      {arm.base().x_m(), arm.base().y_m()}, arm.base().theta_rad(), arm.link_length_m(), arm.link_radius_m()};
}

void MobileRunBuilder::add(const msg::RobotDescription& description) {
  if (description.kind() != msg::ROBOT_MOBILE) return;
  described_radius_m_[description.id().to_string()] = description.mobile().footprint_radius_m();
}

void MobileRunBuilder::set_robot(const std::string& robot_id, double radius_m) {
  robots_[robot_id].radius_m = radius_m;
}

void MobileRunBuilder::set_goal(const std::string& robot_id, Point goal, double tolerance_m) {
  Robot& r = robots_[robot_id];
  r.goal = goal;
  r.tolerance_m = tolerance_m;
}

void MobileRunBuilder::add(const msg::WorldObstacles& world) {
  for (const auto& o : world.obstacles()) {
    if (o.moving()) moving_[o.id()][world.step()] = footprint(o);
  }
  if (have_world_ && world.step() < world_step_) return;  // an older sample arriving late
  have_world_ = true;
  world_step_ = world.step();
  bodies_.clear();
  for (const auto& o : world.obstacles()) {
    if (!o.moving()) bodies_.push_back({body_kind(o.id()), footprint(o), o.id()});
  }
  for (const auto& g : world.gateways()) {
    Gateway& out = gateways_[g.id()];
    const bool was_open = out.id.empty() ? true : out.open;
    out.id = g.id();
    out.centre = {g.pose().x_m(), g.pose().y_m()};
    out.direction_rad = g.pose().theta_rad();
    out.width_m = g.width_m();
    out.door = g.kind() == msg::GATEWAY_DOOR;
    out.open = g.open();
    if (was_open && !g.open() && !out.closed_at_step && world.step() > 0) out.closed_at_step = world.step();
  }
}

void MobileRunBuilder::add(const msg::MobileState& state) {
  Robot& r = robots_[state.robot_id().to_string()];
  r.samples[state.step()] = {
      state.step(), {state.pose().x_m(), state.pose().y_m()}, state.pose().theta_rad(), state.speed_mps()};
}

void MobileRunBuilder::add(const msg::CollisionEvent& event) {
  collisions_.push_back({event.position().x_m(), event.position().y_m()});
}

void MobileRunBuilder::add(const msg::TrackedObstacles& tracks) {
  if (tracks.step() % track_every != 0) return;
  std::vector<TrackMark> marks;
  for (const auto& t : tracks.tracks()) {
    if (!t.moving()) continue;
    marks.push_back({tracks.robot_id().to_string(),
                     t.id(),
                     tracks.step(),
                     {t.position().x_m(), t.position().y_m()},
                     {t.vx_mps(), t.vy_mps()}});
  }
  // A step sent again replaces the first.
  tracks_[{tracks.robot_id().to_string(), tracks.step()}] = std::move(marks);
}

void MobileRunBuilder::add(const msg::TopologicalMap& map) {
  if (map_ && map.revision() < map_->revision()) return;
  map_ = map;
}

void MobileRunBuilder::add(const msg::Plan& plan) {
  plans_[plan.robot_id().to_string()][{plan.epoch(), plan.revision()}] = plan;
}

Point MobileRunBuilder::to_world(const msg::Pose2D& frame, Point local) {
  const double c = std::cos(frame.theta_rad()), s = std::sin(frame.theta_rad());
  return {frame.x_m() + c * local.x - s * local.y, frame.y_m() + s * local.x + c * local.y};
}

std::size_t MobileRunBuilder::states() const {
  std::size_t n = 0;
  for (const auto& [id, r] : robots_) n += r.samples.size();
  return n;
}

MobileScene MobileRunBuilder::scene(const std::string& title, const std::string& caption) const {
  MobileScene s;
  s.title = title;
  s.caption = caption;
  s.bodies = bodies_;
  for (const auto& [id, g] : gateways_) s.gateways.push_back(g);
  for (const auto& [id, steps] : moving_) {
    MovingTrace t;
    t.id = id;
    for (const auto& [step, shape] : steps) {
      t.steps.push_back(step);
      t.footprints.push_back(shape);
    }
    s.moving.push_back(std::move(t));
  }
  for (const auto& [id, r] : robots_) {
    RobotPath p;
    p.id = id;
    const auto described = described_radius_m_.find(id);
    p.radius_m = r.radius_m ? *r.radius_m : described != described_radius_m_.end() ? described->second : 0.35;
    p.goal = r.goal;
    p.goal_tolerance_m = r.tolerance_m;
    for (const auto& [step, sample] : r.samples) p.samples.push_back(sample);
    s.robots.push_back(std::move(p));
  }
  s.collisions = collisions_;
  for (const auto& [key, marks] : tracks_) s.tracks.insert(s.tracks.end(), marks.begin(), marks.end());
  std::map<std::string, msg::Pose2D> frames;
  if (map_) {
    for (const auto& sector : map_->sectors()) {
      frames[sector.id()] = sector.frame();
      Sector out;
      out.id = sector.id();
      for (const auto& p : sector.outline())
        out.outline.push_back(to_world(sector.frame(), {p.x_m(), p.y_m()}));
      s.sectors.push_back(std::move(out));
    }
  }
  for (const auto& [robot, revisions] : plans_) {
    for (const auto& [key, plan] : revisions) {
      Route route;
      route.robot_id = robot;
      route.revision = key.second;
      route.current = key == revisions.rbegin()->first;
      for (const auto& step : plan.steps()) {
        const auto f = frames.find(step.sector());
        if (f == frames.end()) continue;
        route.targets.push_back(to_world(f->second, {step.target().x_m(), step.target().y_m()}));
      }
      s.routes.push_back(std::move(route));
    }
  }
  return s;
}

}  // namespace fzm::figures
