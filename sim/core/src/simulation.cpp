#include "fzm/sim/simulation.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>

namespace fzm::sim {

const char* to_string(EndReason reason) {
  switch (reason) {
    case EndReason::kGoalsMet:
      return "goals_met";
    case EndReason::kError:
      return "error";
    case EndReason::kBadConfig:
      return "bad_config";
    case EndReason::kStepLimit:
      return "step_limit";
    case EndReason::kTimeLimit:
      return "time_limit";
    case EndReason::kInterrupted:
      return "interrupted";
    case EndReason::kControllersSilent:
      return "controllers_silent";
    case EndReason::kCollision:
      return "collision";
  }
  return "?";
}

namespace {

Body wall_body(const Wall& w) {
  Body b;
  b.name = "wall/" + w.id;
  b.kind = BodyKind::kWall;
  b.shape.kind = ShapeKind::kBox;
  b.shape.size_x_m = norm(w.to - w.from);
  b.shape.size_y_m = w.thickness_m;
  b.shape.height_m = w.height_m;
  const Vec2 mid = (w.from + w.to) * 0.5;
  b.pose = {mid.x, mid.y, std::atan2(w.to.y - w.from.y, w.to.x - w.from.x)};
  b.static_geometry = true;
  return b;
}

Body obstacle_body(const Obstacle& o, bool static_geometry) {
  Body b;
  b.name = "obstacle/" + o.id;
  b.kind = BodyKind::kObstacle;
  b.shape = o.shape;
  b.pose = o.pose;
  b.static_geometry = static_geometry;
  return b;
}

Body door_body(const Gateway& g, const World& w) {
  Body b = obstacle_body(door_leaf(g, w.wall_thickness_m, w.wall_height_m), false);
  b.name = "gateway/" + g.id;
  b.kind = BodyKind::kDoor;
  return b;
}

// splitmix64: a counter-based generator, so a beam's noise depends only on
// (seed, step, beam), not on how often the scan was computed.
std::uint64_t mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}
double unit(std::uint64_t bits) {
  return (static_cast<double>(bits >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

void fnv(std::uint64_t& h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
}
template <class T>
void fnv_value(std::uint64_t& h, T v) {
  fnv(h, &v, sizeof v);
}

}  // namespace

Simulation::Simulation(Scenario scenario, std::stop_token stop)
    : scenario_(std::move(scenario)),
      dt_ns_(std::llround(scenario_.clock.dt_s * 1e9)),
      dt_s_(static_cast<double>(dt_ns_) * 1e-9),
      model_(std::make_unique<WorldModel>(scenario_.world.resolution_m, octree_top(scenario_.world))) {
  const World& w = scenario_.world;
  for (const auto& wall : cut_gateways(w.walls, w.gateways)) model_->add(wall_body(wall));
  gateways_ = w.gateways;
  for (const auto& g : gateways_) {
    if (g.kind == GatewayKind::kDoor && !g.open) model_->add(door_body(g, w));
  }
  for (const auto& o : w.obstacles) model_->add(obstacle_body(o, true));
  for (const auto& m : w.moving_obstacles) {
    MoverState state = initial_mover_state(m);
    if (m.behavior == MoverBehavior::kScripted) {
      state.position = m.position_at(0.0);
      state.velocity = m.velocity_at(0.0);
    } else {
      has_pedestrians_ = true;
    }
    movers_.push_back(state);
    Body b;
    b.name = "obstacle/" + m.id;
    b.kind = BodyKind::kMovingObstacle;
    b.shape = m.shape;
    b.pose = {state.position.x, state.position.y, m.theta};
    b.velocity = state.velocity;
    model_->add(b);
  }
  for (const auto& r : w.robots) {
    robots_.emplace_back(r);
    Body b;
    b.name = "robot/" + r.id;
    b.kind = BodyKind::kRobot;
    b.shape.kind = ShapeKind::kCylinder;
    b.shape.radius_m = r.radius_m;
    b.shape.height_m = r.height_m;
    b.pose = robots_.back().pose();
    robot_bodies_.push_back(b.name);
    model_->add(b);
  }
  for (const auto& a : w.arms) arms_.emplace_back(a);
  if (scenario_.clock.mode == ClockMode::kLockstep) {
    // The barrier waits for these (and times them out: expire_*_command).
    for (const auto& id : scenario_.wait_robots)
      if (const int i = robot_index(id); i >= 0)
        robots_[static_cast<std::size_t>(i)].watch().set_timeout_enabled(false);
    for (const auto& id : scenario_.wait_arms)
      if (const int i = arm_index(id); i >= 0)
        arms_[static_cast<std::size_t>(i)].watch().set_timeout_enabled(false);
  }
  link_scans_.resize(arms_.size());
  link_scans_key_.resize(arms_.size());
  if (!model_->build_octree(stop)) throw SimulationStopped("stopped while building the OctoMap");
  for (const auto& g : scenario_.goals) {
    GoalProgress p;
    if (const auto* rg = std::get_if<RobotGoal>(&g)) {
      p.subject = "robot/" + rg->robot_id;
      p.kind = "position";
    } else if (const auto* ag = std::get_if<ArmGoal>(&g)) {
      p.subject = "arm/" + ag->arm_id;
      p.kind = "joints";
    } else {
      p.subject = "robot/" + std::get<MissionGoal>(g).robot_id;
      p.kind = "mission";
    }
    goal_progress_.push_back(p);
  }
  initial_events_ = detect_collisions();
  update_goals();
  hash_state();
}

Simulation::~Simulation() = default;

int Simulation::robot_index(const std::string& id) const {
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    if (robots_[i].spec().id == id) return static_cast<int>(i);
  }
  return -1;
}

int Simulation::arm_index(const std::string& id) const {
  for (std::size_t i = 0; i < arms_.size(); ++i) {
    if (arms_[i].spec().id == id) return static_cast<int>(i);
  }
  return -1;
}

std::optional<std::string> Simulation::apply(const WorldChange& change) {
  auto gateway = [&](const std::string& id) -> Gateway* {
    auto it = std::find_if(gateways_.begin(), gateways_.end(), [&](const Gateway& g) { return g.id == id; });
    return it == gateways_.end() ? nullptr : &*it;
  };
  std::optional<std::string> error;
  if (const auto* open = std::get_if<OpenGateway>(&change)) {
    Gateway* g = gateway(open->id);
    if (!g) return "unknown gateway '" + open->id + "'";
    if (!g->open) {
      model_->remove("gateway/" + g->id);
      g->open = true;
    }
  } else if (const auto* close = std::get_if<CloseGateway>(&change)) {
    Gateway* g = gateway(close->id);
    if (!g) return "unknown gateway '" + close->id + "'";
    if (g->kind == GatewayKind::kOpening) return "'" + close->id + "' is an opening: it cannot close";
    if (g->open) {
      model_->add(door_body(*g, scenario_.world));
      g->open = false;
    }
  } else if (const auto* add = std::get_if<AddObstacle>(&change)) {
    if (add->obstacle.id.empty()) return "an obstacle needs an id";
    if (auto bad = check_shape(add->obstacle.shape)) return "obstacle '" + add->obstacle.id + "': " + *bad;
    const auto& p = add->obstacle.pose;
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta)) return "pose not finite";
    // The limits of a world file (docs/sim.md) hold for what arrives while running too.
    if (!(std::abs(p.x) <= kMaxCoordinate_m && std::abs(p.y) <= kMaxCoordinate_m))
      return "pose outside +-10 km";
    if (!(add->obstacle.shape.bounding_radius() <= kMaxLength_m)) return "obstacle larger than 10 km";
    if (model_->find("obstacle/" + add->obstacle.id))
      return "obstacle '" + add->obstacle.id + "' exists already";
    model_->add(obstacle_body(add->obstacle, false));
  } else if (const auto* mv = std::get_if<MoveObstacle>(&change)) {
    const Body* b = model_->find("obstacle/" + mv->id);
    if (!b) return "unknown obstacle '" + mv->id + "'";
    if (b->kind == BodyKind::kMovingObstacle)
      return "'" + mv->id + "' follows a scripted path: it cannot be moved";
    if (!std::isfinite(mv->pose.x) || !std::isfinite(mv->pose.y) || !std::isfinite(mv->pose.theta)) {
      return "pose not finite";
    }
    if (!(std::abs(mv->pose.x) <= kMaxCoordinate_m && std::abs(mv->pose.y) <= kMaxCoordinate_m))
      return "pose outside +-10 km";
    model_->move(b->name, mv->pose);
  } else if (const auto* rm = std::get_if<RemoveObstacle>(&change)) {
    if (!model_->remove("obstacle/" + rm->id)) return "unknown obstacle '" + rm->id + "'";
  }
  model_->build_octree();
  ++world_revision_;
  return error;
}

std::size_t Simulation::begin_step(std::vector<std::string>* errors) {
  std::size_t applied = 0;
  while (next_event_ < scenario_.events.size() && scenario_.events[next_event_].at_step <= step_) {
    if (auto e = apply(scenario_.events[next_event_].change)) {
      if (errors) errors->push_back("scripted event: " + *e);
    } else {
      ++applied;
    }
    ++next_event_;
  }
  auto requested = std::move(requested_);
  requested_.clear();
  for (const auto& change : requested) {
    if (auto e = apply(change)) {
      if (errors) errors->push_back(*e);
    } else {
      ++applied;
    }
  }
  return applied;
}

void Simulation::scan(std::size_t robot, RangeScanData& out) const {
  const MobileRobot& r = robots_.at(robot);
  const RangeSensorSpec& s = r.spec().sensors;
  const bool full = s.fov_rad >= 2.0 * std::numbers::pi - 1e-9;
  out.angle_increment_rad = full ? s.fov_rad / s.count : (s.count > 1 ? s.fov_rad / (s.count - 1) : 0.0);
  out.angle_min_rad = full ? -std::numbers::pi : (s.count > 1 ? -0.5 * s.fov_rad : 0.0);
  out.range_min_m = s.min_range_m;
  out.range_max_m = s.max_range_m;
  thread_local std::vector<double> angles;
  angles.resize(static_cast<std::size_t>(s.count));
  for (int i = 0; i < s.count; ++i)
    angles[static_cast<std::size_t>(i)] = out.angle_min_rad + i * out.angle_increment_rad;
  model_->cast_ring(r.pose().position(), s.ring_radius_m, s.height_m, r.pose().theta, angles, s.max_range_m,
                    robot_bodies_[robot], out.ranges_m);
  for (std::size_t i = 0; i < out.ranges_m.size(); ++i) {
    double& v = out.ranges_m[i];
    if (!std::isfinite(v)) continue;
    if (s.noise_std_m > 0.0) {
      const std::uint64_t base = mix(s.noise_seed ^ mix(step_ * 0x100000001b3ull + i) ^ mix(robot + 1));
      const double u1 = unit(mix(base)), u2 = unit(mix(base + 1));
      v += s.noise_std_m * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
    }
    v = std::clamp(v, s.min_range_m, s.max_range_m);
  }
}

const std::vector<LinkScan>& Simulation::proximity(std::size_t arm) {
  const auto key = std::make_pair(world_revision_, step_);
  if (link_scans_key_.at(arm) == key) return link_scans_[arm];
  const Arm& a = arms_[arm];
  const auto pts = a.joint_points();
  auto& out = link_scans_[arm];
  out.clear();
  for (std::size_t j = 0; j + 1 < pts.size(); ++j) {
    out.push_back(model_->link_scan(pts[j], pts[j + 1], a.spec().link_radius_m, a.spec().link_z_m,
                                    a.spec().scan_horizon_m));
  }
  link_scans_key_[arm] = key;
  return out;
}

bool Simulation::command_robot(std::size_t robot, const DriveInput& cmd) {
  // The command itself joins the hash, not only its effect: a command that
  // a limit clips to the same motion still shows.
  fnv_value(hash_, robot);
  fnv_value(hash_, cmd.step);
  fnv_value(hash_, cmd.delta_heading_rad);
  fnv_value(hash_, cmd.delta_speed_mps);
  fnv_value(hash_, cmd.valid_for_s);
  return robots_.at(robot).command(cmd, time_s());
}

bool Simulation::command_arm(std::size_t arm, const JointInput& cmd) {
  fnv_value(hash_, arm);
  fnv_value(hash_, cmd.step);
  for (double tau : cmd.motor_command) fnv_value(hash_, tau);
  fnv_value(hash_, cmd.valid_for_s);
  return arms_.at(arm).command(cmd, time_s());
}

void Simulation::fold_into_hash(std::uint64_t digest) {
  fnv_value(hash_, digest);
}

void Simulation::place_robot(std::size_t robot, const Pose2& pose) {
  robots_.at(robot).set_pose(pose);
  model_->move(robot_bodies_[robot], pose);
}

void Simulation::place_arm(std::size_t arm, const std::vector<double>& joints_rad) {
  arms_.at(arm).set_position(joints_rad);
  link_scans_key_.at(arm).reset();
}

void Simulation::place_moving_obstacles() {
  const double t = time_s();
  const auto& list = scenario_.world.moving_obstacles;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const MovingObstacle& m = list[i];
    MoverState& s = movers_[i];
    if (m.behavior == MoverBehavior::kScripted) {
      s.position = m.position_at(t);
      s.velocity = m.velocity_at(t);
    }
    model_->move("obstacle/" + m.id, {s.position.x, s.position.y, m.theta}, s.velocity);
  }
}

// Every walker's step is computed from the states at the start of the step
// (robots, walkers and scripted movers as they stood), so the order of the
// world file does not matter and the run stays a function of its inputs.
void Simulation::walk_pedestrians(double now_s) {
  if (!has_pedestrians_) return;
  if (walker_statics_revision_ != world_revision_) {
    walker_statics_.clear();
    for (const Body* b : model_->bodies()) {
      if (b->kind != BodyKind::kRobot && b->kind != BodyKind::kMovingObstacle) walker_statics_.push_back(b);
    }
    walker_statics_revision_ = world_revision_;
  }
  const std::vector<const Body*>& statics = walker_statics_;
  const auto& list = scenario_.world.moving_obstacles;
  std::vector<MoverState>& next = walker_next_;
  next = movers_;
  std::vector<Neighbour>& others = walker_others_;
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (list[i].behavior == MoverBehavior::kScripted) continue;
    others.clear();
    for (std::size_t j = 0; j < list.size(); ++j) {
      if (j != i)
        others.push_back({movers_[j].position, list[j].shape.bounding_radius(), movers_[j].velocity});
    }
    if (list[i].behavior == MoverBehavior::kPedestrian) {
      for (const auto& r : robots_) {
        const double h = r.pose().theta;
        others.push_back(
            {r.pose().position(), r.spec().radius_m, Vec2{std::cos(h), std::sin(h)} * r.speed()});
      }
    }
    step_pedestrian(list[i], next[i], now_s, dt_s_, others, statics);
  }
  movers_.swap(next);
}

void Simulation::expire_robot_command(std::size_t robot, std::string reason) {
  robots_.at(robot).watch().expire(std::move(reason));
}

void Simulation::expire_arm_command(std::size_t arm, std::string reason) {
  arms_.at(arm).watch().expire(std::move(reason));
}

void Simulation::set_command_timeout(double timeout_s) {
  for (auto& r : robots_) r.watch().set_timeout_s(timeout_s);
  for (auto& a : arms_) a.watch().set_timeout_s(timeout_s);
}

std::vector<CollisionEventData> Simulation::advance() {
  const double now = time_s();
  walk_pedestrians(now);
  for (auto& r : robots_) r.integrate(now, dt_s_);
  for (auto& a : arms_) a.integrate(now, dt_s_);
  ++step_;
  safety_events_.clear();
  auto collect = [&](const char* kind, const std::string& id, CommandWatch& watch) {
    if (!watch.has_transitions()) return;
    for (auto& t : watch.take()) safety_events_.push_back({step_, time_ns(), kind + id, std::move(t)});
  };
  for (auto& r : robots_) collect("robot/", r.spec().id, r.watch());
  for (auto& a : arms_) collect("arm/", a.spec().id, a.watch());
  place_moving_obstacles();
  for (std::size_t i = 0; i < robots_.size(); ++i) model_->move(robot_bodies_[i], robots_[i].pose());
  auto events = detect_collisions();
  update_goals();
  hash_state();
  return events;
}

std::vector<CollisionEventData> Simulation::detect_collisions() {
  struct Touch {
    std::string a, b;
    Contact contact;
    int robot = -1, arm = -1;
  };
  std::vector<Touch> now;
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    for (const auto& c : model_->contacts(robot_bodies_[i])) {
      now.push_back({robot_bodies_[i], c.body, c, static_cast<int>(i), -1});
    }
  }
  for (std::size_t i = 0; i < arms_.size(); ++i) {
    const auto& scans = proximity(i);
    for (std::size_t j = 0; j < scans.size(); ++j) {
      const std::string link = "arm/" + arms_[i].spec().id + "/link" + std::to_string(j + 1);
      for (const auto& c : scans[j].contacts) now.push_back({link, c.body, c, -1, static_cast<int>(i)});
    }
  }
  std::set<std::pair<std::string, std::string>> touching;
  std::vector<CollisionEventData> events;
  for (const auto& t : now) {
    const auto key = t.a < t.b ? std::make_pair(t.a, t.b) : std::make_pair(t.b, t.a);
    if (!touching.insert(key).second) continue;  // robot-robot contacts appear from both sides
    if (touching_.count(key)) continue;          // not a new contact
    CollisionEventData e;
    e.step = step_;
    e.stamp_ns = time_ns();
    e.body_a = t.a;
    e.body_b = t.b;
    e.position = t.contact.position;
    e.penetration_m = std::max(0.0, -t.contact.distance_m);
    e.total_count = ++collision_count_;
    if (t.robot >= 0) robots_[static_cast<std::size_t>(t.robot)].add_collision();
    if (t.arm >= 0) arms_[static_cast<std::size_t>(t.arm)].add_collision();
    if (t.b.rfind("robot/", 0) == 0) {
      const int other = robot_index(t.b.substr(6));
      if (other >= 0) robots_[static_cast<std::size_t>(other)].add_collision();
    }
    events.push_back(std::move(e));
  }
  if (!events.empty()) collided_ = true;
  touching_ = std::move(touching);
  return events;
}

void Simulation::mission_arrived(const std::string& robot_id) {
  missions_arrived_.insert(robot_id);
  update_goals();
}

void Simulation::update_goals() {
  for (std::size_t i = 0; i < scenario_.goals.size(); ++i) {
    GoalProgress& p = goal_progress_[i];
    bool reached = false;
    if (const auto* rg = std::get_if<RobotGoal>(&scenario_.goals[i])) {
      const auto& r = robots_[static_cast<std::size_t>(robot_index(rg->robot_id))];
      p.distance = norm(r.pose().position() - rg->position);
      reached = p.distance <= rg->tolerance_m;
    } else if (const auto* ag = std::get_if<ArmGoal>(&scenario_.goals[i])) {
      const auto& a = arms_[static_cast<std::size_t>(arm_index(ag->arm_id))];
      double worst = 0.0;
      for (std::size_t j = 0; j < ag->joints_rad.size(); ++j) {
        worst = std::max(worst, std::abs(geometry::wrap_angle(a.position()[j] - ag->joints_rad[j])));
      }
      p.distance = worst;
      reached = worst <= ag->tolerance_rad;
    } else {
      const auto& mg = std::get<MissionGoal>(scenario_.goals[i]);
      const auto& r = robots_[static_cast<std::size_t>(robot_index(mg.robot_id))];
      const auto slash = mg.place.rfind('/');
      const Place* place =
          scenario_.world.find_place(slash == std::string::npos ? mg.place : mg.place.substr(slash + 1));
      p.distance = place ? norm(r.pose().position() - place->pose.position()) : -1.0;
      // The planner's word and the ground truth must agree (a place the
      // world does not know is the planner's alone to judge).
      const bool claimed = missions_arrived_.count(mg.robot_id) > 0;
      const bool there = place == nullptr || p.distance <= mg.tolerance_m;
      reached = claimed && there;
      if (claimed && !there && !p.met && !p.arrival_refused) {
        p.arrival_refused = true;
        spdlog::warn("step {}: {} reports its mission arrived {:.2f} m from {} (tolerance {:.2f} m): not met",
                     step_, p.subject, p.distance, mg.place, mg.tolerance_m);
      }
    }
    if (reached && !p.met) {
      p.met = true;
      p.met_step = step_;
    }
  }
}

bool Simulation::all_goals_met() const {
  if (goal_progress_.empty()) return false;
  return std::all_of(goal_progress_.begin(), goal_progress_.end(),
                     [](const GoalProgress& g) { return g.met; });
}

std::optional<EndReason> Simulation::end_reason() const {
  if (all_goals_met()) return EndReason::kGoalsMet;
  if (collided_ && scenario_.end.end_on_collision) return EndReason::kCollision;
  if (step_ >= scenario_.end.step_limit) return EndReason::kStepLimit;
  if (scenario_.end.time_limit_s > 0.0 && time_s() >= scenario_.end.time_limit_s - 1e-9)
    return EndReason::kTimeLimit;
  return std::nullopt;
}

void Simulation::hash_state() {
  fnv_value(hash_, step_);
  for (const auto& r : robots_) {
    fnv_value(hash_, r.pose().x);
    fnv_value(hash_, r.pose().y);
    fnv_value(hash_, r.pose().theta);
    fnv_value(hash_, r.speed());
    fnv_value(hash_, r.collisions());
    fnv_value(hash_, r.refused());
  }
  for (const auto& a : arms_) {
    for (double q : a.position()) fnv_value(hash_, q);
    for (double q : a.velocity()) fnv_value(hash_, q);
    fnv_value(hash_, a.collisions());
    fnv_value(hash_, a.refused());
  }
  for (const auto& m : scenario_.world.moving_obstacles) {
    if (const Body* b = model_->find("obstacle/" + m.id)) {
      fnv_value(hash_, b->pose.x);
      fnv_value(hash_, b->pose.y);
    }
  }
}

std::string Simulation::hex(std::uint64_t h) {
  static const char* digits = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, h >>= 4) s[static_cast<std::size_t>(i)] = digits[h & 0xf];
  return s;
}

}  // namespace fzm::sim
