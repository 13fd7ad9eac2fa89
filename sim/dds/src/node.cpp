#include "fzm/sim/node.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include <spdlog/spdlog.h>

#include "fzm/dds/participant.hpp"
#include "fzm/dds/topics.hpp"
#include "fzm/sim/loader.hpp"
#include "fzm/sim/lockstep.hpp"

namespace fzm::sim {

namespace topics = dds::topics;
using Clock = std::chrono::steady_clock;

namespace {

msg::Pose2D to_msg(const Pose2& p) {
  msg::Pose2D m;
  m.x_m(p.x);
  m.y_m(p.y);
  m.theta_rad(p.theta);
  return m;
}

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

std::optional<WorldChange> from_msg(const msg::WorldCommand& c, std::string& error) {
  const std::string id = c.target_id();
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

}  // namespace

// Written on middleware listener threads, read by the stepping thread: all
// members guarded by `mutex`.
struct SimNode::Inbox {
  std::mutex mutex;
  std::condition_variable cv;
  struct Pending {
    std::uint64_t seq = 0;  // receipt counter; 0 = none yet
    msg::DriveCommand drive;
    msg::JointCommand joint;
  };
  std::map<std::string, Pending, std::less<>> robots;
  std::map<std::string, Pending, std::less<>> arms;
  std::uint64_t received = 0;
  // Which awaited controller has answered which step (configure() makes it
  // before the readers that feed it).
  std::unique_ptr<Lockstep> lockstep;
  std::deque<msg::WorldCommand> world;
  std::deque<std::string> arrived;  // robots whose mission arrived
  // The awaited logger's latest status (--await-logger).
  struct Logger {
    bool seen = false;
    bool ready = false;
    dds::GuidPrefix participant{};
    std::vector<std::string> topics;  // recorded
  } logger;
};

struct SimNode::Endpoints {
  Endpoints(dds::Participant& p, Inbox& inbox, const std::string& await_logger)
      : clock(p, topics::kClock),
        world(p, topics::kWorld),
        collision(p, topics::kCollision),
        mobile_state(p, topics::kMobileState),
        scan(p, topics::kRangeScan),
        arm_state(p, topics::kArmState),
        proximity(p, topics::kLinkProximity),
        local_goal(p, topics::kLocalGoal),
        arm_target(p, topics::kArmTarget),
        nav_request(p, topics::kNavRequest),
        drive(p, topics::kDriveCommand,
              [&inbox](const msg::DriveCommand& c, const dds::SampleMeta&) {
                {
                  std::lock_guard lock(inbox.mutex);
                  auto& slot = inbox.robots[c.robot_id().to_string()];
                  slot.drive = c;
                  slot.seq = ++inbox.received;
                  inbox.lockstep->answer(Lockstep::robot(c.robot_id().to_string()), c.step());
                }
                inbox.cv.notify_all();
              }),
        joint(p, topics::kJointCommand,
              [&inbox](const msg::JointCommand& c, const dds::SampleMeta&) {
                {
                  std::lock_guard lock(inbox.mutex);
                  auto& slot = inbox.arms[c.arm_id().to_string()];
                  slot.joint = c;
                  slot.seq = ++inbox.received;
                  inbox.lockstep->answer(Lockstep::arm(c.arm_id().to_string()), c.step());
                }
                inbox.cv.notify_all();
              }),
        world_command(p, topics::kWorldCommand,
                      [&inbox](const msg::WorldCommand& c, const dds::SampleMeta&) {
                        std::lock_guard lock(inbox.mutex);
                        inbox.world.push_back(c);
                      }),
        mission(p, topics::kMissionStatus, [&inbox](const msg::MissionStatus& s, const dds::SampleMeta&) {
          if (s.state() != msg::MISSION_ARRIVED || s.request_id() != 1) return;
          std::lock_guard lock(inbox.mutex);
          inbox.arrived.push_back(s.robot_id().to_string());
        }) {
    if (await_logger.empty()) return;
    logger_status = std::make_unique<dds::Reader<msg::LoggerStatus>>(
        p, topics::kLoggerStatus,
        [&inbox, await_logger](const msg::LoggerStatus& s, const dds::SampleMeta& m) {
          if (s.name() != await_logger) return;
          std::lock_guard lock(inbox.mutex);
          inbox.logger.seen = true;
          inbox.logger.ready = s.ready();
          std::copy_n(m.writer_guid.begin(), inbox.logger.participant.size(),
                      inbox.logger.participant.begin());
          inbox.logger.topics.clear();
          for (const auto& t : s.topics()) inbox.logger.topics.push_back(t.topic());
        });
  }

  // Every writer of this node with its topic's name.
  std::vector<std::pair<std::string_view, const dds::WriterBase*>> writers() const {
    return {{topics::kClock.spec.name, &clock},
            {topics::kWorld.spec.name, &world},
            {topics::kCollision.spec.name, &collision},
            {topics::kMobileState.spec.name, &mobile_state},
            {topics::kRangeScan.spec.name, &scan},
            {topics::kArmState.spec.name, &arm_state},
            {topics::kLinkProximity.spec.name, &proximity},
            {topics::kLocalGoal.spec.name, &local_goal},
            {topics::kArmTarget.spec.name, &arm_target},
            {topics::kNavRequest.spec.name, &nav_request}};
  }

  dds::Writer<msg::Clock> clock;
  dds::Writer<msg::WorldObstacles> world;
  dds::Writer<msg::CollisionEvent> collision;
  dds::Writer<msg::MobileState> mobile_state;
  dds::Writer<msg::RangeScan> scan;
  dds::Writer<msg::ArmState> arm_state;
  dds::Writer<msg::LinkProximity> proximity;
  dds::Writer<msg::LocalGoal> local_goal;
  dds::Writer<msg::ArmTarget> arm_target;
  dds::Writer<msg::NavigationRequest> nav_request;
  dds::Reader<msg::DriveCommand> drive;
  dds::Reader<msg::JointCommand> joint;
  dds::Reader<msg::WorldCommand> world_command;
  dds::Reader<msg::MissionStatus> mission;
  std::unique_ptr<dds::Reader<msg::LoggerStatus>> logger_status;  // --await-logger only
  // Applied receipts per robot / arm (the stepping thread only).
  std::map<std::string, std::uint64_t> applied;
};

SimNode::SimNode() : inbox_(std::make_unique<Inbox>()) {}
SimNode::~SimNode() = default;

void SimNode::add_options(CLI::App& app) {
  app.add_option("--scenario", options_.scenario_file, "scenario file (YAML, docs/sim.md)")->required();
  app.add_option("--mode", options_.mode, "override the scenario's clock mode")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--summary", options_.summary_file,
                 "write the run's summary (JSON) to this file at the end");
  app.add_option("--step-limit", options_.step_limit, "override the scenario's step limit")
      ->check(CLI::PositiveNumber);
  app.add_option("--step-timeout", options_.step_timeout_s, "lockstep: seconds to wait for a step's commands")
      ->check(CLI::PositiveNumber);
  app.add_option("--min-subscribers", options_.min_subscribers,
                 "before step 0, wait for this many readers of the state topics (a logger, a test)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--await-logger", options_.await_logger,
                 "before step 0, wait until the fzm-logger of this name reports ready and has matched every "
                 "writer of fzm-sim it records (fzm run --record)");
  app.add_option("--realtime-factor", options_.realtime_factor, "realtime: simulated seconds per wall second")
      ->check(CLI::PositiveNumber);
}

Scenario SimNode::load(const NodeOptions& options) {
  Scenario sc;
  try {
    sc = load_scenario_file(options.scenario_file);
  } catch (const LoadError& e) {
    throw app::ConfigError(e.what());
  }
  if (options.mode == "lockstep") sc.clock.mode = ClockMode::kLockstep;
  if (options.mode == "realtime") sc.clock.mode = ClockMode::kRealtime;
  if (options.step_limit) sc.end.step_limit = *options.step_limit;
  if (options.step_timeout_s) sc.clock.step_timeout_s = *options.step_timeout_s;
  if (options.realtime_factor) sc.clock.realtime_factor = *options.realtime_factor;
  return sc;
}

void SimNode::configure(app::ServiceContext& context) {
  sim_ = std::make_unique<Simulation>(load(options_));
  const auto& sc = sim_->scenario();
  inbox_->lockstep = std::make_unique<Lockstep>(
      Lockstep::Config{sc.wait_robots, sc.wait_arms, sc.clock.step_timeout_s, options_.resend_interval_s,
                       sc.clock.max_consecutive_timeouts});
  endpoints_ = std::make_unique<Endpoints>(context.participant, *inbox_, options_.await_logger);
  spdlog::info("scenario '{}': {} robot(s), {} arm(s), {} bodies, {} OctoMap leaves, {} mode",
               sim_->scenario().name, sim_->robots().size(), sim_->arms().size(), sim_->model().size(),
               sim_->model().octree_leaves(),
               sim_->scenario().clock.mode == ClockMode::kLockstep ? "lockstep" : "realtime");
}

void SimNode::cleanup() {
  endpoints_.reset();
}

void SimNode::publish_goals() {
  for (const auto& g : sim_->scenario().goals) {
    if (const auto* rg = std::get_if<RobotGoal>(&g)) {
      msg::LocalGoal m;
      m.robot_id(rg->robot_id);
      m.goal_id(1);
      m.position().x_m(rg->position.x);
      m.position().y_m(rg->position.y);
      m.tolerance_m(rg->tolerance_m);
      m.max_speed_mps(rg->max_speed_mps);
      m.stop_at_goal(rg->stop_at_goal);
      m.active(true);
      endpoints_->local_goal.write(m);
    } else if (const auto* ag = std::get_if<ArmGoal>(&g)) {
      msg::ArmTarget m;
      m.arm_id(ag->arm_id);
      m.target_id(1);
      m.joint_target_rad(ag->joints_rad);
      m.tolerance_rad(ag->tolerance_rad);
      endpoints_->arm_target.write(m);
    } else {
      const auto& mg = std::get<MissionGoal>(g);
      msg::NavigationRequest m;
      m.robot_id(mg.robot_id);
      m.request_id(1);
      m.goal_place(mg.place);
      m.has_pose(false);
      m.cancel(false);
      endpoints_->nav_request.write(m);
    }
  }
}

void SimNode::publish_step(bool with_clock, bool running) {
  const std::uint64_t k = sim_->step();
  const std::int64_t t = sim_->time_ns();
  if (with_clock) {
    msg::Clock c;
    c.step(k);
    c.sim_time_ns(t);
    c.dt_s(static_cast<double>(sim_->dt_ns()) * 1e-9);
    c.mode(sim_->scenario().clock.mode == ClockMode::kLockstep ? msg::CLOCK_MODE_LOCKSTEP
                                                               : msg::CLOCK_MODE_REALTIME);
    c.running(running);
    endpoints_->clock.write(c);
  }
  RangeScanData scan;
  for (std::size_t i = 0; i < sim_->robots().size(); ++i) {
    const auto& r = sim_->robots()[i];
    msg::MobileState s;
    s.robot_id(r.spec().id);
    s.step(k);
    s.stamp_ns(t);
    s.pose(to_msg(r.pose()));
    s.speed_mps(r.speed());
    s.collisions(r.collisions());
    s.refused_commands(r.refused());
    endpoints_->mobile_state.write(s);
    sim_->scan(i, scan);
    msg::RangeScan m;
    m.robot_id(r.spec().id);
    m.step(k);
    m.stamp_ns(t);
    m.angle_min_rad(static_cast<float>(scan.angle_min_rad));
    m.angle_increment_rad(static_cast<float>(scan.angle_increment_rad));
    m.range_min_m(static_cast<float>(scan.range_min_m));
    m.range_max_m(static_cast<float>(scan.range_max_m));
    m.ranges_m().resize(scan.ranges_m.size());
    for (std::size_t b = 0; b < scan.ranges_m.size(); ++b)
      m.ranges_m()[b] = static_cast<float>(scan.ranges_m[b]);
    endpoints_->scan.write(m);
  }
  for (std::size_t i = 0; i < sim_->arms().size(); ++i) {
    const auto& a = sim_->arms()[i];
    msg::ArmState s;
    s.arm_id(a.spec().id);
    s.step(k);
    s.stamp_ns(t);
    s.joint_position_rad(a.position());
    s.joint_velocity_radps(a.velocity());
    s.collisions(a.collisions());
    s.refused_commands(a.refused());
    endpoints_->arm_state.write(s);
    msg::LinkProximity p;
    p.arm_id(a.spec().id);
    p.step(k);
    p.stamp_ns(t);
    p.horizon_m(a.spec().scan_horizon_m);
    for (const auto& l : sim_->proximity(i)) {
      msg::LinkDistance d;
      d.left_detected(l.left_detected);
      d.left_m(l.left_m);
      d.right_detected(l.right_detected);
      d.right_m(l.right_m);
      p.links().push_back(d);
    }
    endpoints_->proximity.write(p);
  }
}

void SimNode::publish_world() {
  msg::WorldObstacles w;
  w.step(sim_->step());
  w.stamp_ns(sim_->time_ns());
  for (const Body* b : sim_->model().bodies()) {
    if (b->kind == BodyKind::kRobot) continue;
    msg::Obstacle o;
    o.id(b->name);
    o.shape(to_msg(b->shape.kind));
    o.pose(to_msg(b->pose));
    o.size_x_m(b->shape.size_x_m);
    o.size_y_m(b->shape.size_y_m);
    o.radius_m(b->shape.radius_m);
    o.height_m(b->shape.height_m);
    for (const auto& p : b->shape.polygon) {
      msg::Point2D q;
      q.x_m(p.x);
      q.y_m(p.y);
      o.polygon().push_back(q);
    }
    o.moving(b->kind == BodyKind::kMovingObstacle);
    o.vx_mps(b->velocity.x);
    o.vy_mps(b->velocity.y);
    w.obstacles().push_back(o);
  }
  for (const auto& g : sim_->gateways()) {
    msg::GatewayState s;
    s.id(g.id);
    s.kind(g.kind == GatewayKind::kDoor ? msg::GATEWAY_DOOR : msg::GATEWAY_OPENING);
    s.pose(to_msg({g.centre.x, g.centre.y, g.wall_direction}));
    s.width_m(g.width_m);
    s.open(g.open);
    w.gateways().push_back(s);
  }
  endpoints_->world.write(w);
}

void SimNode::publish_collisions(const std::vector<CollisionEventData>& events) {
  for (const auto& e : events) {
    msg::CollisionEvent m;
    m.step(e.step);
    m.stamp_ns(e.stamp_ns);
    m.body_a(e.body_a);
    m.body_b(e.body_b);
    m.position().x_m(e.position.x);
    m.position().y_m(e.position.y);
    m.penetration_m(e.penetration_m);
    m.total_count(e.total_count);
    endpoints_->collision.write(m);
    spdlog::warn("collision at step {}: {} - {} (penetration {:.3f} m, {} so far)", e.step, e.body_a,
                 e.body_b, e.penetration_m, e.total_count);
  }
}

void SimNode::drain_world_requests() {
  std::deque<msg::WorldCommand> world;
  std::deque<std::string> arrived;
  {
    std::lock_guard lock(inbox_->mutex);
    world.swap(inbox_->world);
    arrived.swap(inbox_->arrived);
  }
  for (const auto& c : world) {
    std::string error;
    if (auto change = from_msg(c, error)) {
      sim_->request_change(std::move(*change));
    } else {
      spdlog::warn("world command {} refused: {}", c.command_id(), error);
    }
  }
  for (const auto& id : arrived) sim_->mission_arrived(id);
}

std::string SimNode::logger_waiting() const {
  std::lock_guard lock(inbox_->mutex);
  const auto& l = inbox_->logger;
  if (!l.seen) return "no status from fzm-logger '" + options_.await_logger + "'";
  // Both halves of each match: the logger's readers have matched the
  // writers it awaits (its `ready`), and each writer here has matched the
  // logger's reader (this side), else step 0 could go to a reader that does
  // not know it yet and be lost.
  std::string out = l.ready ? "" : "fzm-logger '" + options_.await_logger + "' not ready";
  for (const auto& [topic, writer] : endpoints_->writers()) {
    if (std::find(l.topics.begin(), l.topics.end(), topic) == l.topics.end()) continue;
    if (!writer->events().readers.any_of_participant(l.participant))
      out += (out.empty() ? "" : ", ") + std::string(topic) + " writer not matched by the logger";
  }
  return out;
}

bool SimNode::wait_for_controllers(app::ServiceContext& context) {
  const auto& sc = sim_->scenario();
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(sc.clock.startup_timeout_s));
  const auto needed = static_cast<std::size_t>(options_.min_subscribers);
  auto ready = [&] {
    if (!sc.world.robots.empty() && endpoints_->mobile_state.matched() < needed) return false;
    if (!sc.world.arms.empty() && endpoints_->arm_state.matched() < needed) return false;
    if (!sc.wait_robots.empty() &&
        (endpoints_->drive.matched() == 0 || endpoints_->mobile_state.matched() == 0))
      return false;
    if (!sc.wait_arms.empty() && (endpoints_->joint.matched() == 0 || endpoints_->arm_state.matched() == 0))
      return false;
    return options_.await_logger.empty() || logger_waiting().empty();
  };
  while (!ready()) {
    if (Clock::now() >= deadline || context.shutdown.requested()) return false;
    context.shutdown.wait_for(std::chrono::milliseconds(10));
  }
  return true;
}

bool SimNode::wait_for_commands(app::ServiceContext& context) {
  std::unique_lock lock(inbox_->mutex);
  Lockstep& barrier = *inbox_->lockstep;
  barrier.begin(sim_->step(), Clock::now());
  for (;;) {
    const auto now = Clock::now();
    const auto next = barrier.poll(now);
    if (next == Lockstep::Next::kAdvance) return true;
    if (next == Lockstep::Next::kTimeout) return !barrier.give_up();
    if (context.shutdown.requested()) return true;  // the caller ends the run
    if (next == Lockstep::Next::kResend) {
      lock.unlock();
      publish_step(false, true);
      lock.lock();
      continue;
    }
    inbox_->cv.wait_until(lock, std::min(barrier.wake_at(), now + std::chrono::milliseconds(50)));
  }
}

void SimNode::apply_commands(bool lockstep) {
  const std::uint64_t k = sim_->step();
  std::lock_guard lock(inbox_->mutex);
  const Lockstep& barrier = *inbox_->lockstep;
  for (auto& [id, slot] : inbox_->robots) {
    const int index = sim_->robot_index(id);
    auto& applied = endpoints_->applied["robot/" + id];
    if (index < 0 || slot.seq == applied) continue;
    // Stale: an awaited controller's answer to an earlier step.
    if (lockstep && !barrier.applies(Lockstep::robot(id), slot.drive.step())) continue;
    applied = slot.seq;
    const auto& c = slot.drive;
    if (!sim_->command_robot(static_cast<std::size_t>(index),
                             {c.step(), c.delta_heading_rad(), c.delta_speed_mps(), c.valid_for_s()})) {
      spdlog::warn("step {}: drive command for {} refused: {}", k, id,
                   check_drive(sim_->robots()[static_cast<std::size_t>(index)].spec(),
                               {c.step(), c.delta_heading_rad(), c.delta_speed_mps(), c.valid_for_s()})
                       .value_or("?"));
    }
  }
  for (auto& [id, slot] : inbox_->arms) {
    const int index = sim_->arm_index(id);
    auto& applied = endpoints_->applied["arm/" + id];
    if (index < 0 || slot.seq == applied) continue;
    if (lockstep && !barrier.applies(Lockstep::arm(id), slot.joint.step())) continue;
    applied = slot.seq;
    const auto& c = slot.joint;
    const JointInput in{c.step(), std::vector<double>(c.motor_command().begin(), c.motor_command().end()),
                        c.valid_for_s()};
    if (!sim_->command_arm(static_cast<std::size_t>(index), in)) {
      spdlog::warn("step {}: joint command for {} refused: {}", k, id,
                   check_joint(sim_->arms()[static_cast<std::size_t>(index)].spec(), in).value_or("?"));
    }
  }
}

void SimNode::write_summary(const Summary& summary) const {
  if (options_.summary_file.empty()) return;
  std::ofstream out(options_.summary_file);
  out << to_json(summary) << "\n";
  out.close();
  if (!out) spdlog::error("cannot write the summary to '{}'", options_.summary_file);
}

int SimNode::run(app::ServiceContext& context) {
  const auto& sc = sim_->scenario();
  const bool lockstep = sc.clock.mode == ClockMode::kLockstep;
  const auto wall_start = Clock::now();
  std::optional<EndReason> end;
  if ((options_.min_subscribers > 0 || !options_.await_logger.empty() ||
       (lockstep && !(sc.wait_robots.empty() && sc.wait_arms.empty()))) &&
      !wait_for_controllers(context)) {
    spdlog::error(
        "no controller appeared within {} s (readers of states: mobile {}, arm {}; command writers: "
        "drive {}, joint {}{}{})",
        sc.clock.startup_timeout_s, endpoints_->mobile_state.matched(), endpoints_->arm_state.matched(),
        endpoints_->drive.matched(), endpoints_->joint.matched(), options_.await_logger.empty() ? "" : "; ",
        options_.await_logger.empty() ? "" : logger_waiting());
    end = context.shutdown.requested() ? EndReason::kInterrupted : EndReason::kControllersSilent;
  }
  publish_goals();
  publish_collisions(sim_->initial_events());
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(static_cast<double>(sim_->dt_ns()) * 1e-9 / sc.clock.realtime_factor));
  auto next_tick = Clock::now();
  std::uint64_t last_world_revision = std::numeric_limits<std::uint64_t>::max();
  while (!end) {
    drain_world_requests();
    std::vector<std::string> errors;
    sim_->begin_step(&errors);
    for (const auto& e : errors) spdlog::warn("step {}: world change refused: {}", sim_->step(), e);
    if (sim_->world_revision() != last_world_revision ||
        (sim_->has_moving_obstacles() && sim_->step() % 10 == 0)) {
      publish_world();
      last_world_revision = sim_->world_revision();
    }
    publish_step(true, true);
    if (lockstep) {
      if (!wait_for_commands(context)) {
        end = EndReason::kControllersSilent;
        break;
      }
    } else {
      next_tick += period;
      const auto now = Clock::now();
      if (next_tick > now)
        context.shutdown.wait_for(next_tick - now);
      else
        next_tick = now;  // behind: do not try to catch up
    }
    if (context.shutdown.requested()) {
      end = EndReason::kInterrupted;
      break;
    }
    apply_commands(lockstep);
    publish_collisions(sim_->advance());
    end = sim_->end_reason();
  }
  // The final state, and a clock sample saying the run is over.
  publish_step(true, false);
  auto summary = summarize(*sim_, *end);
  summary.wall_time_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  {
    std::lock_guard lock(inbox_->mutex);
    summary.lockstep_timeouts = inbox_->lockstep->timeouts();
  }
  write_summary(summary);
  spdlog::info("run ended: {} after {} steps ({:.2f} s simulated, {:.2f} s wall), {} collision(s), hash {}",
               to_string(*end), summary.steps, summary.sim_time_s, summary.wall_time_s, summary.collisions,
               summary.state_hash);
  // Give reliable writers a moment to deliver the last samples.
  context.shutdown.wait_for(std::chrono::milliseconds(200));
  return static_cast<int>(*end);
}

}  // namespace fzm::sim
