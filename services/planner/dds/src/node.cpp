#include "node.hpp"

#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <cstdio>

#include "convert.hpp"
#include "fzm/dds/lockstep_msg.hpp"

namespace fzm::planner {

namespace topics = dds::topics;
using namespace dds_edge;

PlannerNode::PlannerNode(dds::Participant& participant, std::shared_ptr<const TopologicalMap> map,
                         NodeOptions options)
    : map_(std::move(map)),
      options_(std::move(options)),
      planner_(map_),
      tracks_awaited_(std::chrono::duration_cast<lockstep::AwaitedStreams::Clock::duration>(
          std::chrono::duration<double>(options_.tracks_wait_s))),
      ledger_(options_.lockstep_name) {
  // Fail at start-up on bad execution parameters, not on the first plan.
  if (options_.geometric) Executor probe(map_, options_.execution);
  auto reader = [this, &participant](auto& slot, const auto& topic) {
    using T = typename std::decay_t<decltype(topic)>::Type;
    slot = std::make_unique<dds::Reader<T>>(
        participant, topic, [this](const T& sample, const dds::SampleMeta&) { push(sample); });
  };
  if (options_.topological) {
    plan_writer_ = std::make_unique<dds::Writer<msg::Plan>>(participant, topics::kPlan);
    status_writer_ = std::make_unique<dds::Writer<msg::MissionStatus>>(participant, topics::kMissionStatus);
    map_writer_ = std::make_unique<dds::Writer<msg::TopologicalMap>>(participant, topics::kTopologicalMap);
    map_writer_->write(to_msg(*map_));
  }
  if (options_.geometric) {
    goal_writer_ = std::make_unique<dds::Writer<msg::LocalGoal>>(participant, topics::kLocalGoal);
    step_writer_ = std::make_unique<dds::Writer<msg::StepStatus>>(participant, topics::kStepStatus);
  }
  ack_writer_ = std::make_unique<dds::Writer<msg::StepAck>>(participant, topics::kStepAck);
  if (options_.topological) {
    reader(request_reader_, topics::kNavRequest);
    reader(step_reader_, topics::kStepStatus);
  }
  if (options_.geometric) {
    reader(plan_reader_, topics::kPlan);
    reader(nav_reader_, topics::kNavStatus);
    if (options_.door_states) reader(world_reader_, topics::kWorld);
    if (options_.tracks) reader(tracks_reader_, topics::kTracks);
  }
  reader(state_reader_, topics::kMobileState);
  reader(clock_reader_, topics::kClock);
}

PlannerNode::~PlannerNode() {
  // Readers first: no callback may run once the queue goes.
  clock_reader_.reset();
  tracks_reader_.reset();
  world_reader_.reset();
  nav_reader_.reset();
  state_reader_.reset();
  plan_reader_.reset();
  step_reader_.reset();
  request_reader_.reset();
}

template <class T>
void PlannerNode::push(const T& sample) noexcept {
  // Nothing may escape a DDS callback (a bad_alloc here is all that could).
  try {
    {
      std::lock_guard lock(mutex_);
      queue_.emplace_back(sample);
    }
    cv_.notify_one();
  } catch (...) {
    ++counters_.errors;
  }
}

void PlannerNode::process(std::chrono::milliseconds wait) {
  std::deque<Event> batch;
  {
    std::unique_lock lock(mutex_);
    cv_.wait_for(lock, wait, [this] { return !queue_.empty(); });
    batch.swap(queue_);
  }
  bool heard = false;
  for (const Event& e : batch) {
    heard = heard || std::holds_alternative<msg::Clock>(e) || std::holds_alternative<msg::MobileState>(e);
    hold(e);
  }
  // A simulator back from a silence resumes the missions before its samples are handled.
  check_silence(heard);
  advance();
}

void PlannerNode::check_silence(bool heard_now) {
  const auto now = std::chrono::steady_clock::now();
  if (heard_now) {
    sim_heard_ = now;
    sim_gone_ = false;
    if (sim_silent_) {
      sim_silent_ = false;
      spdlog::warn("planner: the simulator is back: missions resumed");
      for (auto& [robot, m] : missions_) publish(robot, m->resume("resumed: the simulator is back"), false);
    }
    return;
  }
  // Wall clock on purpose: a dead simulator stops simulated time too. Under a
  // lockstep clock a live one re-sends its state every 0.25 s while it waits.
  if (!sim_heard_) return;
  const std::chrono::duration<double> silent = now - *sim_heard_;
  if (!sim_gone_ && silent.count() >= std::max(options_.sim_exit_after_s, options_.sim_silence_s))
    sim_gone_ = true;
  if (sim_silent_ || silent.count() < options_.sim_silence_s) return;
  sim_silent_ = true;
  char why[128];
  std::snprintf(why, sizeof why, "no clock or state from the simulator for %.1f s", options_.sim_silence_s);
  spdlog::warn("planner: {}: missions paused", why);
  // Unstamped (as fzm-navigator's NAV_STOPPED on peer loss): not an answer
  // to any step, so a simulator that was only slow hashes nothing of it.
  for (auto& [robot, m] : missions_) publish(robot, m->pause(why), false);
}

std::uint64_t PlannerNode::instance_epoch() {
  if (!epoch_) {
    // docs/planner.md, "Epochs": the lockstep step keeps lockstep runs
    // reproducible; in real time the wall clock makes every start unique.
    // The first clock this instance saw: step 0 in a run it started with,
    // the latched newest clock's step for one restarted later.
    lockstep_epoch_ = first_clock_ && first_clock_->lockstep;
    const auto wall = std::chrono::duration_cast<std::chrono::microseconds>(
        std::chrono::system_clock::now().time_since_epoch());
    epoch_ = fzm::planner::instance_epoch(
        lockstep_epoch_ ? std::optional<std::uint64_t>(first_clock_->step) : std::nullopt,
        static_cast<std::uint64_t>(wall.count()));
    spdlog::info("planner: epoch {} ({})", *epoch_, lockstep_epoch_ ? "lockstep step + 1" : "wall clock, us");
  }
  return *epoch_;
}

void PlannerNode::hold(const Event& event) {
  if (const auto* t = std::get_if<msg::TrackedObstacles>(&event); t && manifest_.active()) {
    const std::string robot = t->robot_id().to_string();
    tracks_awaited_.seen(robot, t->step());
    tracks_held_[robot].push_back(*t);
    return;
  }
  if (const auto* c = std::get_if<msg::Clock>(&event)) {
    clock_step_ = c->step();
    manifest_ = dds::manifest_of(*c);
    if (!first_clock_) first_clock_ = FirstClock{c->step(), manifest_.active()};
    if (!c->running()) clock_ended_ = true;
    return;
  }
  std::visit(
      [this, &event](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        if constexpr (!std::is_same_v<T, msg::Clock>) {
          std::string key;
          std::string_view topic;
          if constexpr (std::is_same_v<T, msg::NavigationRequest>) topic = topics::kNavRequest.spec.name;
          if constexpr (std::is_same_v<T, msg::StepStatus>) topic = topics::kStepStatus.spec.name;
          if constexpr (std::is_same_v<T, msg::Plan>) topic = topics::kPlan.spec.name;
          if constexpr (std::is_same_v<T, msg::MobileState>) topic = topics::kMobileState.spec.name;
          if constexpr (std::is_same_v<T, msg::NavigationStatus>) topic = topics::kNavStatus.spec.name;
          if constexpr (std::is_same_v<T, msg::TrackedObstacles>) topic = topics::kTracks.spec.name;
          if constexpr (std::is_same_v<T, msg::WorldObstacles>) {
            topic = topics::kWorld.spec.name;
          } else {
            key = m.robot_id().to_string();
          }
          const lockstep::Origin origin = dds::from_msg(m.origin());
          // The simulator sending the acknowledged step again: its ack was
          // lost or is late, so acknowledge again.
          if constexpr (std::is_same_v<T, msg::MobileState>) {
            if (acked_ && m.step() == *acked_ && origin.writer == lockstep::kSimulator) resent_ = true;
          }
          held_.push(event, topic, key, origin);
        }
      },
      event);
}

void PlannerNode::advance() {
  if (!clock_step_) {
    // A stamped sample before the first clock (the scenario's request) waits
    // for the step it belongs to; an unstamped one (a user's) is handled now.
    handle_all(held_.release(lockstep::Manifest::before_first_clock()));
    return;
  }
  if (!manifest_.active()) {
    step_ = clock_step_.value_or(0);
    handle_all(held_.release_all());
    return;
  }
  if (resent_ && acked_ == clock_step_) ack_writer_->write(dds::step_ack(ledger_, *acked_));
  resent_ = false;
  if (!clock_step_ || acked_ == clock_step_) return;
  const auto reads = [this](std::string_view topic, std::string_view) {
    if (topic == topics::kMobileState.spec.name) return true;
    if (options_.topological &&
        (topic == topics::kNavRequest.spec.name || topic == topics::kStepStatus.spec.name))
      return true;
    return options_.geometric && (topic == topics::kPlan.spec.name || topic == topics::kNavStatus.spec.name ||
                                  (options_.door_states && topic == topics::kWorld.spec.name));
  };
  if (const auto missing = held_.missing(manifest_, reads); !missing.empty()) {
    report_wait(missing);  // the rest of step k's inputs is on its way
    return;
  }
  if (tracks_pending(*clock_step_)) return;
  step_ = *clock_step_;
  handle_all(held_.release(manifest_));
  handle_tracks(step_);
  acked_ = step_;
  ack_writer_->write(dds::step_ack(ledger_, step_));
}

std::size_t PlannerNode::matched_writers(std::string_view topic) const {
  const auto count = [](const auto& reader) { return reader ? reader->matched() : 0; };
  if (topic == topics::kMobileState.spec.name) return count(state_reader_);
  if (topic == topics::kNavRequest.spec.name) return count(request_reader_);
  if (topic == topics::kStepStatus.spec.name) return count(step_reader_);
  if (topic == topics::kPlan.spec.name) return count(plan_reader_);
  if (topic == topics::kNavStatus.spec.name) return count(nav_reader_);
  if (topic == topics::kWorld.spec.name) return count(world_reader_);
  if (topic == topics::kTracks.spec.name) return count(tracks_reader_);
  return 0;
}

void PlannerNode::report_wait(const std::vector<lockstep::Mark>& missing) {
  // The simulator names only who did not answer; this says why, once per
  // step: the samples step k's manifest lists that have not come.
  const auto now = std::chrono::steady_clock::now();
  if (waiting_step_ != clock_step_) {
    waiting_step_ = clock_step_;
    waiting_since_ = now;
    wait_reported_ = false;
  }
  const std::chrono::duration<double> waited = now - waiting_since_;
  if (wait_reported_ || waited < lockstep::kReportMissingAfter) return;
  wait_reported_ = true;
  const std::string what =
      lockstep::describe_missing(missing, [this](std::string_view topic) { return matched_writers(topic); });
  spdlog::warn("planner: step {}: still waiting after {:.1f} s for {}", *clock_step_, waited.count(), what);
}

template <class M>
void PlannerNode::stamp(M& sample, std::string_view topic, const std::string& robot) {
  // Only answers to a lockstep step are stamped: without a manifest nobody
  // gates on them, and a stamped sample would wait for one.
  if (manifest_.active() && clock_step_) sample.origin(dds::to_msg(ledger_.stamp(topic, robot, step_)));
}

void PlannerNode::handle_all(std::vector<Event> events) {
  for (const Event& e : events) {
    ++counters_.events;
    try {
      handle(e);
    } catch (const std::exception& ex) {
      ++counters_.errors;
      spdlog::error("planner: {}", ex.what());
    }
  }
}

void PlannerNode::handle(const Event& event) {
  std::visit(
      [this](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, msg::NavigationRequest>) on_request(m);
        if constexpr (std::is_same_v<T, msg::StepStatus>) on_step_status(m);
        if constexpr (std::is_same_v<T, msg::Plan>) on_plan(m);
        if constexpr (std::is_same_v<T, msg::MobileState>) on_state(m);
        if constexpr (std::is_same_v<T, msg::NavigationStatus>) on_nav_status(m);
        if constexpr (std::is_same_v<T, msg::WorldObstacles>) on_world(m);
        if constexpr (std::is_same_v<T, msg::TrackedObstacles>) on_tracks(m);
        if constexpr (std::is_same_v<T, msg::Clock>) {
        }  // hold() keeps the clock
      },
      event);
}

Mission& PlannerNode::mission(const std::string& robot) {
  auto& slot = missions_[robot];
  if (!slot) {
    MissionOptions o;
    o.max_replans = options_.max_replans;
    o.epoch = instance_epoch();
    o.arrival_tolerance_m = options_.arrival_tolerance_m;
    slot = std::make_unique<Mission>(robot, planner_, o);
  }
  return *slot;
}

Executor& PlannerNode::executor(const std::string& robot) {
  auto& slot = executors_[robot];
  if (!slot) {
    // Goal ids of a restarted geometric level start past its old instance's
    // (the navigator's status names the goal id it follows): 1 in a run
    // started with it, else from the epoch (step x 1000, or the wall clock's ms).
    const std::uint64_t e = instance_epoch();
    const std::uint64_t base = lockstep_epoch_ ? (e - 1) * 1000 : e / 1000;
    const auto first = static_cast<std::uint32_t>(base % 0x7fffffffULL) + 1;
    slot = std::make_unique<Executor>(map_, options_.execution, first);
    for (const auto& [id, open] : gateway_open_) {
      if (!open) slot->on_gateway_state(id, false);
    }
  }
  return *slot;
}

void PlannerNode::on_request(const msg::NavigationRequest& r) {
  const std::string robot = r.robot_id().to_string();
  const auto pose = poses_.find(robot);
  spdlog::info("planner: {}: request {}: {}{}", robot, r.request_id(), r.cancel() ? "cancel " : "go to ",
               r.goal_place());
  publish(robot, mission(robot).on_request(
                     from_msg(r), pose == poses_.end() ? std::nullopt : std::optional<Pose2>(pose->second)));
}

void PlannerNode::on_step_status(const msg::StepStatus& s) {
  const std::string robot = s.robot_id().to_string();
  auto it = missions_.find(robot);
  if (it != missions_.end()) publish(robot, it->second->on_step(from_msg(s)));
}

void PlannerNode::on_plan(const msg::Plan& p) {
  const std::string robot = p.robot_id().to_string();
  std::string error;
  const auto plan = from_msg(p, *map_, error);
  if (!plan) {
    ++counters_.errors;
    spdlog::error("planner: {}: plan {} revision {} refused: {}", robot, p.request_id(), p.revision(), error);
    return;
  }
  publish(robot, executor(robot).on_plan(*plan));
}

void PlannerNode::on_state(const msg::MobileState& s) {
  const std::string robot = s.robot_id().to_string();
  const Pose2 pose = from_msg(s.pose());
  poses_[robot] = pose;
  if (options_.topological) {
    if (auto it = missions_.find(robot); it != missions_.end()) publish(robot, it->second->on_pose(pose));
  }
  if (options_.geometric) {
    if (auto it = executors_.find(robot); it != executors_.end()) publish(robot, it->second->on_pose(pose));
  }
}

void PlannerNode::on_nav_status(const msg::NavigationStatus& s) {
  const std::string robot = s.robot_id().to_string();
  if (auto it = executors_.find(robot); it != executors_.end())
    publish(robot, it->second->on_nav_status(s.goal_id(), from_msg(s.state())));
}

void PlannerNode::on_world(const msg::WorldObstacles& w) {
  for (const msg::GatewayState& g : w.gateways()) {
    auto [it, fresh] = gateway_open_.try_emplace(g.id(), g.open());
    if (!fresh && it->second == g.open()) continue;
    it->second = g.open();
    if (fresh && g.open()) continue;
    spdlog::info("planner: gateway {} is {}", g.id(), g.open() ? "open" : "closed");
    for (auto& [robot, ex] : executors_) publish(robot, ex->on_gateway_state(g.id(), g.open()));
  }
}

bool PlannerNode::tracks_pending(std::uint64_t k) {
  // The navigator writes step k - 1's tracks before its acknowledgement of
  // k - 1, so before step k begins; they may still be on their way. A
  // robot whose tracks were never seen (a navigator without tracking) is
  // not waited for; one whose tracks stop is waited for once, then
  // forgotten until they come again.
  if (!options_.geometric) return false;
  const auto answer = tracks_awaited_.check(k, std::chrono::steady_clock::now());
  if (!answer.late.empty())
    spdlog::warn(
        "planner: step {}: no tracks of step {} from {} after {:.1f} s: answered without them, "
        "and not waited for again until they come",
        k, k - 1, fmt::join(answer.late, ", "), options_.tracks_wait_s);
  return answer.wait;
}

void PlannerNode::handle_tracks(std::uint64_t k) {
  for (auto& [robot, held] : tracks_held_) {
    // A sample replaces the last: only the newest measured before step k counts now.
    const msg::TrackedObstacles* newest = nullptr;
    for (const auto& t : held)
      if (t.step() < k && (!newest || t.step() >= newest->step())) newest = &t;
    if (!newest) continue;
    const msg::TrackedObstacles sample = *newest;
    std::erase_if(held, [k](const msg::TrackedObstacles& t) { return t.step() < k; });
    ++counters_.events;
    try {
      on_tracks(sample);
    } catch (const std::exception& ex) {
      ++counters_.errors;
      spdlog::error("planner: {}", ex.what());
    }
  }
}

void PlannerNode::on_tracks(const msg::TrackedObstacles& t) {
  // Unstamped (the navigator marks no step with them, docs/navigator.md):
  // in a lockstep run held for the step after their own (handle_tracks),
  // else taken as they come; their own stamp is the dwell's clock.
  const std::string robot = t.robot_id().to_string();
  if (auto it = executors_.find(robot); it != executors_.end())
    publish(robot, it->second->on_tracks(static_cast<double>(t.stamp_ns()) * 1e-9, from_msg(t)));
}

void PlannerNode::publish(const std::string& robot, const MissionOutput& out, bool stamped) {
  if (out.plan) {
    ++counters_.plans;
    // In the chapter's verbs, then in its words (docs/planner.md, "The plan in the chapter's words").
    const std::vector<PlanStep>& plan_steps = out.plan->plan.steps;
    const std::vector<Verb> verbs = chapter_verbs(plan_steps);
    std::string steps;
    for (std::size_t i = 0; i < plan_steps.size(); ++i)
      steps += (steps.empty() ? "" : ", ") + std::string(to_string(verbs[i])) + " " + plan_steps[i].object;
    spdlog::info("planner: {}: plan {} revision {}: {}", robot, out.plan->request_id, out.plan->revision,
                 steps.empty() ? "(stop)" : steps);
    if (!plan_steps.empty())
      spdlog::info("planner: {}: plan {} revision {} in words: {}", robot, out.plan->request_id,
                   out.plan->revision, plan_prose(plan_steps, *map_));
    auto m = to_msg(robot, *out.plan, *map_);
    if (stamped) stamp(m, topics::kPlan.spec.name, robot);
    plan_writer_->write(m);
  }
  if (out.status) {
    spdlog::info("planner: {}: mission {} {}: step {}/{}, {:.0f} %, {}", robot, out.status->request_id,
                 to_string(out.status->state), out.status->current_step, out.status->step_count,
                 100.0 * out.status->progress, out.status->reason);
    auto m = to_msg(*out.status);
    if (stamped) stamp(m, topics::kMissionStatus.spec.name, robot);
    status_writer_->write(m);
  }
}

void PlannerNode::publish(const std::string& robot, const ExecutionOutput& out) {
  for (const LocalGoalCommand& g : out.goals) {
    ++counters_.goals;
    spdlog::debug("planner: {}: local goal {} ({:.2f}, {:.2f}){}", robot, g.goal_id, g.position.x,
                  g.position.y, g.active ? "" : " cancel");
    auto m = to_msg(robot, g);
    stamp(m, topics::kLocalGoal.spec.name, robot);
    goal_writer_->write(m);
  }
  for (const StepReport& r : out.reports) {
    if (r.state != StepState::kActive || r.reason.find("stuck") != std::string::npos)
      spdlog::info("planner: {}: step {} {}: {} (in {} at {:.2f}, {:.2f})", robot, r.step_index,
                   to_string(r.state), r.reason, r.sector, r.pose.x, r.pose.y);
    auto m = to_msg(robot, r);
    stamp(m, topics::kStepStatus.spec.name, robot);
    step_writer_->write(m);
  }
}

}  // namespace fzm::planner
