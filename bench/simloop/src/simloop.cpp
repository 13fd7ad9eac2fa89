#include "fzm/navigator/simloop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <variant>

#include "fzm/geometry/polygon.hpp"
#include "fzm/navigator/collision_class.hpp"

namespace fzm::navigator::simloop {

double distance_to(const sim::Body& body, sim::Vec2 p) {
  if (body.shape.kind == sim::ShapeKind::kCylinder) {
    return std::max(0.0, geometry::norm(p - body.pose.position()) - body.shape.radius_m);
  }
  const std::vector<sim::Vec2> outline = body.shape.outline(body.pose);
  if (outline.empty()) return std::numeric_limits<double>::infinity();
  if (geometry::point_in_polygon(p, outline)) return 0.0;
  return geometry::distance_to_boundary(outline, p);
}

double clearance(const sim::WorldModel& model, sim::Vec2 p, double radius_m, const std::string& self) {
  double best = std::numeric_limits<double>::infinity();
  for (const sim::Body* b : model.bodies()) {
    if (b->name == self) continue;
    best = std::min(best, distance_to(*b, p) - radius_m);
  }
  return best;
}

ClearanceOracle::ClearanceOracle(sim::Scenario scenario)
    : scenario_(std::move(scenario)), built_(std::make_unique<sim::Simulation>(scenario_)) {}

ClearanceOracle::~ClearanceOracle() = default;

double ClearanceOracle::operator()(const std::string& id, sim::Vec2 p, double t_s) const {
  const sim::RobotSpec* spec = scenario_.world.find_robot(id);
  if (!spec) return std::numeric_limits<double>::quiet_NaN();
  double best = std::numeric_limits<double>::infinity();
  for (const sim::Body* b : built_->model().bodies()) {
    if (b->kind == sim::BodyKind::kRobot || b->kind == sim::BodyKind::kMovingObstacle) continue;
    best = std::min(best, distance_to(*b, p) - spec->radius_m);
  }
  for (const auto& m : scenario_.world.moving_obstacles) {
    sim::Body b;
    b.shape = m.shape;
    const sim::Vec2 at = m.position_at(t_s);
    b.pose = {at.x, at.y, m.theta};
    best = std::min(best, distance_to(b, p) - spec->radius_m);
  }
  return best;
}

RunResult run(const sim::Scenario& scenario, const NavigatorParams& params, const ControllerSet& controllers,
              const RunOptions& options) {
  sim::Simulation simulation(scenario);
  struct Driven {
    std::size_t index;
    Navigator nav;
    RobotTrace trace;
    std::string body;
  };
  std::vector<Driven> driven;
  for (const auto& g : scenario.goals) {
    const auto* rg = std::get_if<sim::RobotGoal>(&g);
    if (!rg) continue;
    const int i = simulation.robot_index(rg->robot_id);
    if (i < 0) continue;
    Driven d{static_cast<std::size_t>(i), Navigator(params, controllers), {}, "robot/" + rg->robot_id};
    d.trace.id = rg->robot_id;
    d.trace.min_clearance_m = std::numeric_limits<double>::infinity();
    Goal goal;
    goal.id = 1;
    goal.x_m = rg->position.x;
    goal.y_m = rg->position.y;
    goal.tolerance_m = rg->tolerance_m;
    goal.max_speed_mps = rg->max_speed_mps;
    goal.stop_at_goal = rg->stop_at_goal;
    d.nav.set_goal(goal);
    driven.push_back(std::move(d));
  }
  const std::uint64_t limit = options.step_limit ? options.step_limit : scenario.end.step_limit;
  const double dt = static_cast<double>(simulation.dt_ns()) * 1e-9;
  sim::RangeScanData scan;
  std::vector<float> ranges;
  RunResult result;
  // Ground truth for the collision classes: every robot's and mover's
  // position and velocity at every step.
  struct MoverCollision {
    std::size_t robot, mover, step;
  };
  std::vector<MoverCollision> mover_collisions;
  std::vector<std::vector<sim::Vec2>> robot_positions(driven.size()), robot_velocities(driven.size());
  result.mover_paths.resize(simulation.movers().size());
  auto record = [&] {
    for (std::size_t k = 0; k < driven.size(); ++k) {
      const sim::MobileRobot& robot = simulation.robots()[driven[k].index];
      const double h = robot.pose().theta;
      robot_positions[k].push_back(robot.pose().position());
      robot_velocities[k].push_back(sim::Vec2{std::cos(h), std::sin(h)} * robot.speed());
    }
    for (std::size_t j = 0; j < simulation.movers().size(); ++j) {
      result.mover_paths[j].push_back(simulation.movers()[j].position);
    }
  };
  record();
  std::optional<sim::EndReason> end;
  while (!end) {
    simulation.begin_step();
    for (auto& d : driven) {
      const sim::MobileRobot& robot = simulation.robots()[d.index];
      simulation.scan(d.index, scan);
      ranges.assign(scan.ranges_m.begin(), scan.ranges_m.end());
      StepInput in;
      in.step = simulation.step();
      in.time_s = static_cast<double>(simulation.time_ns()) * 1e-9;  // as the node does from stamp_ns
      in.dt_s = dt;
      in.x_m = robot.pose().x;
      in.y_m = robot.pose().y;
      in.heading_rad = robot.pose().theta;
      in.speed_mps = robot.speed();
      // As fzm::msg::RangeScan carries them: float on the wire.
      in.scan = {static_cast<float>(scan.angle_min_rad), static_cast<float>(scan.angle_increment_rad),
                 static_cast<float>(scan.range_min_m), static_cast<float>(scan.range_max_m), ranges};
      const StepOutput out = d.nav.step(in);
      const double clear =
          clearance(simulation.model(), robot.pose().position(), robot.spec().radius_m, d.body);
      d.trace.min_clearance_m = std::min(d.trace.min_clearance_m, clear);
      if (options.record_path) {
        d.trace.path.push_back({in.time_s, in.x_m, in.y_m, in.heading_rad, in.speed_mps, out.state,
                                out.delta_heading_rad, out.delta_speed_mps, out.nearest_obstacle_m,
                                out.obstacle_angle_rad, out.theta_rad, clear,
                                d.nav.last_threat().found && d.nav.last_threat().moving
                                    ? d.nav.last_threat().distance_m
                                    : std::numeric_limits<double>::infinity(),
                                out.guarded,
                                d.nav.last_approach().found ? d.nav.last_approach().distance_m
                                                            : std::numeric_limits<double>::infinity()});
      }
      if (const Tracker* tracker = d.nav.tracker(); tracker != nullptr) {
        // A track the tracker calls moving, on this mover (ground truth).
        const auto on = [](const Track& t, const sim::MoverState& m) {
          return t.confirmed && t.moving &&
                 std::hypot(t.position.x() - m.position.x, t.position.y() - m.position.y) <=
                     kPhantomDistanceM;
        };
        const auto tracks = tracker->tracks();
        const auto& movers = simulation.movers();
        d.trace.phantom_steps += std::any_of(tracks.begin(), tracks.end(),
                                             [&](const Track& t) {
                                               return t.confirmed && t.moving &&
                                                      std::none_of(movers.begin(), movers.end(),
                                                                   [&](const auto& m) { return on(t, m); });
                                             })
                                     ? 1
                                     : 0;
        for (const auto& m : movers) {
          if (std::hypot(in.x_m - m.position.x, in.y_m - m.position.y) > kNearMoverM) continue;
          ++d.trace.mover_near_steps;
          d.trace.mover_tracked_steps +=
              std::any_of(tracks.begin(), tracks.end(), [&](const Track& t) { return on(t, m); }) ? 1 : 0;
        }
      }
      d.trace.stuck_steps += out.state == NavState::kStuck ? 1 : 0;
      d.trace.escaping_steps += out.state == NavState::kEscaping ? 1 : 0;
      simulation.command_robot(
          d.index, {in.step, out.delta_heading_rad, out.delta_speed_mps, params.command_valid_for_s});
    }
    const std::vector<sim::CollisionEventData> events = simulation.advance();
    record();
    for (const auto& e : events) {
      for (std::size_t k = 0; k < driven.size(); ++k) {
        const std::string& body = driven[k].body;
        if (e.body_a != body && e.body_b != body) continue;
        const std::string& other = e.body_a == body ? e.body_b : e.body_a;
        const auto& movers = scenario.world.moving_obstacles;
        const auto it = std::find_if(movers.begin(), movers.end(), [&](const sim::MovingObstacle& m) {
          return other == "obstacle/" + m.id;
        });
        if (it == movers.end()) {
          ++driven[k].trace.collisions_at_fault;  // a wall, a box, a door, a robot: the robot drove into it
          driven[k].trace.collision_log.push_back(
              {simulation.time_s(), other, "at fault", simulation.robots()[driven[k].index].speed()});
        } else {
          ++driven[k].trace.collisions_moving;
          mover_collisions.push_back({k, static_cast<std::size_t>(it - movers.begin()),
                                      static_cast<std::size_t>(simulation.step())});
        }
      }
    }
    end = simulation.end_reason();
    if (!end && simulation.step() >= limit) end = sim::EndReason::kStepLimit;
  }
  for (const MoverCollision& c : mover_collisions) {
    const sim::MobileRobot& robot = simulation.robots()[driven[c.robot].index];
    collision::RobotLimits limits;
    limits.radius_m = robot.spec().radius_m;
    limits.max_speed_mps = robot.spec().max_speed_mps;
    limits.max_accel_mps2 = robot.spec().max_accel_mps2;
    limits.sensor_range_m = robot.spec().sensors.max_range_m;
    collision::MotionHistory h;
    h.dt_s = dt;
    h.robot_position = robot_positions[c.robot];
    h.robot_velocity = robot_velocities[c.robot];
    h.mover_position = result.mover_paths[c.mover];
    h.mover_radius_m = scenario.world.moving_obstacles[c.mover].shape.bounding_radius();
    auto& t = driven[c.robot].trace;
    const collision::CollisionClass cls = collision::classify_mover_collision(h, c.step, limits);
    const sim::Vec2 to = h.mover_position[c.step] - h.robot_position[c.step];
    const double d = geometry::norm(to);
    t.collision_log.push_back(
        {static_cast<double>(c.step) * dt, "obstacle/" + scenario.world.moving_obstacles[c.mover].id,
         collision::to_string(cls), d > 0.0 ? geometry::dot(h.robot_velocity[c.step], to) / d : 0.0});
    switch (cls) {
      case collision::CollisionClass::kAtFault:
        ++t.collisions_at_fault;
        break;
      case collision::CollisionClass::kNotAtFault:
        ++t.collisions_not_at_fault;
        break;
      case collision::CollisionClass::kUnavoidable:
        ++t.collisions_unavoidable;
        break;
    }
  }
  result.end = *end;
  result.goals_met = simulation.all_goals_met();
  result.steps = simulation.step();
  result.sim_time_s = simulation.time_s();
  result.collisions = simulation.collision_count();
  for (auto& d : driven) {
    const sim::MobileRobot& robot = simulation.robots()[d.index];
    d.trace.path_length_m = robot.path_length();
    d.trace.collisions = robot.collisions();
    d.trace.refused_commands = robot.refused();
    for (const auto& g : simulation.goals()) {
      if (g.subject == "robot/" + d.trace.id && g.met) {
        d.trace.goal_met = true;
        d.trace.time_to_goal_s = static_cast<double>(g.met_step) * dt;
      }
    }
    result.robots.push_back(std::move(d.trace));
  }
  return result;
}

}  // namespace fzm::navigator::simloop
