#pragma once
// The other side of the planner's contract, played by the conformance kit
// (fzm conform planner…, tests/planner/dds_test.cpp): point robots and
// whatever of the system the planner under test does not run itself.
// Runs in the calling process over the project's factory, on the caller's
// own domain. Every record the callbacks touch is guarded by `mutex`.
//
// What it plays depends on the target (`Target`):
// - kBoth (a whole planner): mission requests in; the robots back: each
//   moves a fixed stride per tick straight towards its newest active
//   LocalGoal and publishes MobileState and NavigationStatus (the
//   simulator and the navigator), and a world topic with door states.
// - kTopological (the topological level alone): requests and robot states
//   in, and the geometric level's StepStatus back: each step of the newest
//   plan reported STEP_ACTIVE, the robot put at the step's target (every
//   sector frame of the kit's maps is the odometry frame), then STEP_DONE.
// - kGeometric (the geometric level alone): plans in (plan()), the robots
//   back as for kBoth.
// It records what the planner publishes: plans, mission statuses, local
// goals, step statuses, the map, step acks and heartbeats. With
// Protocol::kLockstep its requests, plans and states are stamped (writer
// "sim") and lockstep_step() plays step k as fzm-sim does (docs/sim.md).

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include "fzm/dds/lockstep_msg.hpp"
#include "fzm/dds/participant.hpp"
#include "fzm/lockstep/lockstep.hpp"

namespace fzm::conform {

class FakeRobots {
 public:
  enum class Target { kBoth, kTopological, kGeometric };
  enum class Protocol { kLegacy, kLockstep };

  explicit FakeRobots(int domain, Target target = Target::kBoth, Protocol protocol = Protocol::kLegacy,
                      std::vector<std::string> participants = {"planner"})
      : target_(target),
        protocol_(protocol),
        participants_(std::move(participants)),
        participant_({.domain_id = domain, .name = "fake-robots"}),
        state_(participant_, dds::topics::kMobileState),
        nav_(participant_, dds::topics::kNavStatus),
        world_(participant_, dds::topics::kWorld),
        request_(participant_, dds::topics::kNavRequest),
        plan_(participant_, dds::topics::kPlan),
        step_writer_(participant_, dds::topics::kStepStatus),
        clock_(participant_, dds::topics::kClock),
        goal_reader_(participant_, dds::topics::kLocalGoal,
                     [this](const msg::LocalGoal& g, const dds::SampleMeta&) {
                       std::lock_guard lock(mutex);
                       goals[g.robot_id().to_string()].push_back(g);
                     }),
        plan_reader_(participant_, dds::topics::kPlan,
                     [this](const msg::Plan& p, const dds::SampleMeta&) {
                       std::lock_guard lock(mutex);
                       plans[p.robot_id().to_string()].push_back(p);
                     }),
        status_reader_(participant_, dds::topics::kMissionStatus,
                       [this](const msg::MissionStatus& s, const dds::SampleMeta&) {
                         std::lock_guard lock(mutex);
                         const auto robot = s.robot_id().to_string();
                         statuses[robot].push_back(s);
                         const auto it = robots_.find(robot);
                         if (it != robots_.end()) poses_at_status[robot].push_back(it->second);
                       }),
        step_reader_(participant_, dds::topics::kStepStatus,
                     [this](const msg::StepStatus& s, const dds::SampleMeta&) {
                       if (target_ == Target::kTopological) return;  // our own reports
                       std::lock_guard lock(mutex);
                       steps[s.robot_id().to_string()].push_back(s);
                     }),
        map_reader_(participant_, dds::topics::kTopologicalMap,
                    [this](const msg::TopologicalMap& m, const dds::SampleMeta&) {
                      std::lock_guard lock(mutex);
                      map = m;
                    }),
        ack_reader_(participant_, dds::topics::kStepAck,
                    [this](const msg::StepAck& a, const dds::SampleMeta&) {
                      std::lock_guard lock(mutex);
                      acks[{a.participant().to_string(), a.step()}].push_back(a);
                      outputs_.merge(dds::from_msg(a.outputs()));
                      cv_.notify_all();
                    },
                    {.depth = 1000}),
        heartbeat_reader_(participant_, dds::topics::kHeartbeat,
                          [this](const msg::Heartbeat& h, const dds::SampleMeta&) {
                            std::lock_guard lock(mutex);
                            heartbeats.insert(h.name().to_string());
                          }) {}

  FakeRobots(const FakeRobots&) = delete;
  FakeRobots& operator=(const FakeRobots&) = delete;

  dds::Participant& participant() { return participant_; }
  bool lockstep() const { return protocol_ == Protocol::kLockstep; }

  struct Pose {
    double x = 0.0, y = 0.0, theta = 0.0;
  };

  void add_robot(const std::string& id, double x, double y, double theta) {
    std::lock_guard lock(mutex);
    robots_[id] = {x, y, theta};
  }
  Pose pose(const std::string& robot) {
    std::lock_guard lock(mutex);
    return robots_.at(robot);
  }

  // Waits until the target's endpoints of the contract this double plays
  // match ours (the step ack too with the lockstep protocol). The door
  // states (fzm/sim/world) are optional for a planner and not waited for.
  bool wait_matched(std::chrono::milliseconds timeout) {
    for (const auto& e : endpoints())
      if (!e.wait(timeout)) return false;
    return true;
  }

  // Which of the contract's endpoints are matched, and which saw an
  // incompatible QoS offer or request: "fzm/mobile/state: matched" lines.
  std::string endpoint_report() {
    std::ostringstream out;
    for (const auto& e : endpoints()) {
      out << e.topic << ": " << (e.matched() > 0 ? "matched" : "NOT matched");
      if (e.incompatible() > 0) out << ", incompatible QoS seen " << e.incompatible() << " time(s)";
      out << "\n";
    }
    return out.str();
  }

  void request(const std::string& robot, std::uint32_t id, const std::string& place, bool cancel = false) {
    msg::NavigationRequest r;
    r.robot_id(robot);
    r.request_id(id);
    r.goal_place(place);
    r.cancel(cancel);
    if (lockstep()) r.origin(dds::to_msg(ledger_.stamp(dds::topics::kNavRequest.spec.name, robot, step_)));
    request_.write(r);
  }

  // Plays the topological level (Target::kGeometric): a plan.
  void plan(msg::Plan p) {
    if (lockstep())
      p.origin(dds::to_msg(ledger_.stamp(dds::topics::kPlan.spec.name, p.robot_id().to_string(), step_)));
    plan_.write(p);
  }

  // Plays the geometric level (Target::kTopological): one step report.
  void step_status(const msg::StepStatus& s) { step_writer_.write(s); }

  void set_gateway(const std::string& id, bool open) {
    gateways_[id] = open;
    msg::WorldObstacles w;
    w.step(tick_);
    for (const auto& [gid, o] : gateways_) {
      msg::GatewayState g;
      g.id(gid);
      g.kind(msg::GATEWAY_DOOR);
      g.open(o);
      w.gateways().push_back(g);
    }
    world_.write(w);
  }

  // Lockstep: the next clocks' manifests list `mark` as written, whether or
  // not anything was (a participant's output that never arrives).
  void list_output(const lockstep::Mark& mark) {
    std::lock_guard lock(mutex);
    outputs_.merge({mark});
  }

  void clock(std::uint64_t step, bool running = true) {
    msg::Clock c;
    c.step(step);
    c.sim_time_ns(static_cast<std::int64_t>(step) * 50'000'000);
    c.dt_s(0.05);
    c.mode(msg::CLOCK_MODE_LOCKSTEP);
    c.running(running);
    if (lockstep()) {
      // The manifest of step k: the participants' outputs up to their
      // answers to step k-1, and this double's own stamps up to step k's.
      lockstep::Manifest m;
      {
        std::lock_guard lock(mutex);
        m = outputs_;
      }
      m.merge(ledger_.marks());
      for (const auto& p : participants_) c.participants().push_back(p);
      c.manifest(dds::to_msg(m.marks()));
    }
    clock_.write(c);
  }

  // One tick: every robot moves and reports (see the class comment).
  void tick(double stride = 0.05) {
    ++tick_;
    if (target_ == Target::kTopological) {
      play_geometric_level();
      return;
    }
    std::map<std::string, Pose> robots;
    {
      std::lock_guard lock(mutex);
      robots = robots_;
    }
    for (auto& [id, r] : robots) {
      std::optional<msg::LocalGoal> goal;
      {
        std::lock_guard lock(mutex);
        auto it = goals.find(id);
        if (it != goals.end() && !it->second.empty()) goal = it->second.back();
      }
      msg::NavState state = msg::NAV_IDLE;
      double to_go = 0.0;
      if (goal && goal->active()) {
        const double dx = goal->position().x_m() - r.x;
        const double dy = goal->position().y_m() - r.y;
        to_go = std::hypot(dx, dy);
        if (to_go > 1e-9) {
          const double k = std::min(1.0, stride / to_go);
          r.x += k * dx;
          r.y += k * dy;
          r.theta = std::atan2(dy, dx);
          path[id].push_back({r.x, r.y});
        }
        to_go = std::hypot(goal->position().x_m() - r.x, goal->position().y_m() - r.y);
        state = to_go <= goal->tolerance_m() ? msg::NAV_ARRIVED : msg::NAV_MOVING;
      }
      {
        std::lock_guard lock(mutex);
        robots_[id] = r;
      }
      write_state(id, r);
      msg::NavigationStatus n;
      n.robot_id(id);
      n.step(tick_);
      n.goal_id(goal ? goal->goal_id() : 0);
      n.state(state);
      n.distance_to_goal_m(to_go);
      n.nearest_obstacle_m(INFINITY);
      nav_.write(n);
    }
  }

  // Lockstep: plays step k as fzm-sim does: stamps every robot's state,
  // writes Clock{k} with its manifest, the states, then re-sends them every
  // 0.25 s until every participant's ack for step k is in, at most
  // `timeout`. True when the step was acknowledged.
  bool lockstep_step(std::uint64_t k, std::chrono::milliseconds timeout) {
    step_ = k;
    tick_ = k;
    std::map<std::string, Pose> robots;
    {
      std::lock_guard lock(mutex);
      robots = robots_;
    }
    for (const auto& [id, r] : robots) state_origin(id, k);
    clock(k);
    const auto send = [&] {
      for (const auto& [id, r] : robots) write_state(id, r);
    };
    send();
    const auto acked = [&] {
      for (const auto& p : participants_)
        if (acks.count({p, k}) == 0) return false;
      return true;
    };
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    std::unique_lock lock(mutex);
    while (!acked()) {
      const auto now = std::chrono::steady_clock::now();
      if (now >= deadline) return false;
      if (!cv_.wait_for(
              lock,
              std::min<std::chrono::steady_clock::duration>(deadline - now, std::chrono::milliseconds(250)),
              acked)) {
        lock.unlock();
        send();
        lock.lock();
      }
    }
    return true;
  }

  std::optional<msg::MissionStatus> last_status(const std::string& robot) {
    std::lock_guard lock(mutex);
    auto it = statuses.find(robot);
    if (it == statuses.end() || it->second.empty()) return std::nullopt;
    return it->second.back();
  }

  bool ended(const std::string& robot) {
    const auto s = last_status(robot);
    return s && (s->state() == msg::MISSION_ARRIVED || s->state() == msg::MISSION_FAILED ||
                 s->state() == msg::MISSION_CANCELLED);
  }

  // Ticks every `period` until `done` holds or `timeout` passes; `each` runs before every tick.
  template <class Done, class Each>
  bool run(Done done, Each each, std::chrono::milliseconds timeout,
           std::chrono::milliseconds period = std::chrono::milliseconds(2)) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      if (done()) return true;
      each();
      tick();
      std::this_thread::sleep_for(period);
    }
    return done();
  }
  template <class Done>
  bool run_until(Done done, std::chrono::milliseconds timeout,
                 std::chrono::milliseconds period = std::chrono::milliseconds(2)) {
    return run(
        done, [] {}, timeout, period);
  }

  // Target::kTopological: the newest plan of `robot` this double executes,
  // and the index of the step it is in (steps().size() when done).
  std::optional<msg::Plan> executing(const std::string& robot) {
    std::lock_guard lock(mutex);
    const auto it = executions_.find(robot);
    if (it == executions_.end()) return std::nullopt;
    return it->second.plan;
  }
  // Target::kTopological: while held, the robots stay where they are
  // (their states still written) and no step is reported.
  void hold_steps(bool hold) {
    std::lock_guard lock(mutex);
    holding_ = hold;
  }
  std::size_t executing_step(const std::string& robot) {
    std::lock_guard lock(mutex);
    const auto it = executions_.find(robot);
    return it == executions_.end() ? 0 : it->second.step;
  }

  std::mutex mutex;  // guards the records below and the robots' poses
  std::map<std::string, std::vector<msg::LocalGoal>> goals;
  std::map<std::string, std::vector<msg::Plan>> plans;
  std::map<std::string, std::vector<msg::MissionStatus>> statuses;
  std::map<std::string, std::vector<Pose>> poses_at_status;  // the robot's pose as each status came
  std::map<std::string, std::vector<msg::StepStatus>> steps;
  std::optional<msg::TopologicalMap> map;
  std::map<std::pair<std::string, std::uint64_t>, std::vector<msg::StepAck>> acks;
  std::set<std::string> heartbeats;
  std::map<std::string, std::vector<std::pair<double, double>>> path;  // the test thread only

 private:
  struct Endpoint {
    std::string_view topic;
    const dds::WriterBase* writer = nullptr;
    const dds::ReaderBase* reader = nullptr;
    bool wait(std::chrono::milliseconds t) const {
      return writer ? writer->wait_for_matched(1, t) : reader->wait_for_matched(1, t);
    }
    std::size_t matched() const { return writer ? writer->events().matched : reader->events().matched; }
    std::uint64_t incompatible() const {
      return writer ? writer->events().incompatible_qos : reader->events().incompatible_qos;
    }
  };

  // The topics the target reads from this double and writes to it.
  std::vector<Endpoint> endpoints() const {
    namespace t = dds::topics;
    const auto w = [](const dds::WriterBase& x, std::string_view topic) {
      return Endpoint{topic, &x, nullptr};
    };
    const auto r = [](const dds::ReaderBase& x, std::string_view topic) {
      return Endpoint{topic, nullptr, &x};
    };
    std::vector<Endpoint> out{w(state_, t::kMobileState.spec.name), w(clock_, t::kClock.spec.name)};
    if (target_ != Target::kGeometric) {
      out.push_back(w(request_, t::kNavRequest.spec.name));
      out.push_back(r(plan_reader_, t::kPlan.spec.name));
      out.push_back(r(status_reader_, t::kMissionStatus.spec.name));
    }
    if (target_ == Target::kTopological) out.push_back(w(step_writer_, t::kStepStatus.spec.name));
    if (target_ == Target::kGeometric) {
      out.push_back(w(plan_, t::kPlan.spec.name));
      out.push_back(r(step_reader_, t::kStepStatus.spec.name));
    }
    if (target_ != Target::kTopological) {
      out.push_back(w(nav_, t::kNavStatus.spec.name));
      out.push_back(r(goal_reader_, t::kLocalGoal.spec.name));
    }
    if (lockstep()) out.push_back(r(ack_reader_, t::kStepAck.spec.name));
    return out;
  }

  void write_state(const std::string& id, const Pose& r) {
    msg::MobileState s;
    s.robot_id(id);
    s.step(tick_);
    s.stamp_ns(static_cast<std::int64_t>(tick_) * 50'000'000);
    s.pose().x_m(r.x);
    s.pose().y_m(r.y);
    s.pose().theta_rad(r.theta);
    if (lockstep()) s.origin(dds::to_msg(state_origin(id, tick_)));
    state_.write(s);
  }

  // Lockstep: the origin of `robot`'s state for step k, stamped once per
  // step (a re-send keeps its seq).
  lockstep::Origin state_origin(const std::string& robot, std::uint64_t k) {
    const auto it = state_origins_.find(robot);
    if (it != state_origins_.end() && it->second.step == k) return it->second;
    return state_origins_[robot] = ledger_.stamp(dds::topics::kMobileState.spec.name, robot, k);
  }

  // Target::kTopological: each robot on the newest plan (greatest epoch,
  // then request and revision) goes through its steps, three ticks each:
  // STEP_ACTIVE and the robot put at the step's target, its state written,
  // then STEP_DONE. A plan with no steps stops it.
  void play_geometric_level() {
    std::lock_guard lock(mutex);
    for (auto& [id, r] : robots_) {
      const auto pit = plans.find(id);
      if (pit != plans.end() && !pit->second.empty()) {
        const msg::Plan* newest = &pit->second.front();
        const auto key = [](const msg::Plan& p) {
          return std::make_tuple(p.epoch(), p.request_id(), p.revision());
        };
        for (const auto& p : pit->second)
          if (key(p) > key(*newest)) newest = &p;
        auto& e = executions_[id];
        if (!e.plan || key(*e.plan) != key(*newest)) e = {*newest, 0, 0};
      }
      auto it = executions_.find(id);
      if (it != executions_.end() && !holding_) {
        auto& e = it->second;
        const auto& steps_of = e.plan->steps();
        if (e.step < steps_of.size()) {
          const auto& s = steps_of[e.step];
          if (e.phase == 0) {
            r = {s.target().x_m(), s.target().y_m(), s.target().theta_rad()};
            step_writer_.write(report(*e.plan, e.step, msg::STEP_ACTIVE, r));
          }
          if (e.phase == 3) {
            step_writer_.write(report(*e.plan, e.step, msg::STEP_DONE, r));
            ++e.step;
            e.phase = 0;
          } else {
            ++e.phase;
          }
        }
      }
      write_state(id, r);
    }
  }

  static msg::StepStatus report(const msg::Plan& p, std::size_t index, msg::StepState state, const Pose& r) {
    msg::StepStatus s;
    s.robot_id(p.robot_id());
    s.epoch(p.epoch());
    s.request_id(p.request_id());
    s.revision(p.revision());
    s.step_index(static_cast<std::uint32_t>(index));
    s.state(state);
    s.sector(p.steps()[index].sector());
    s.pose().x_m(r.x);
    s.pose().y_m(r.y);
    s.pose().theta_rad(r.theta);
    return s;
  }

  struct Execution {
    std::optional<msg::Plan> plan;
    std::size_t step = 0;
    int phase = 0;
  };

  Target target_;
  Protocol protocol_;
  std::vector<std::string> participants_;
  lockstep::OutputLedger ledger_{std::string(lockstep::kSimulator)};
  lockstep::Manifest outputs_;  // guarded by mutex
  std::uint64_t step_ = 0;      // lockstep: the step being played
  std::map<std::string, lockstep::Origin> state_origins_;
  std::condition_variable cv_;
  std::map<std::string, Pose> robots_;           // guarded by mutex
  std::map<std::string, Execution> executions_;  // guarded by mutex
  bool holding_ = false;                         // guarded by mutex
  std::map<std::string, bool> gateways_;
  unsigned long long tick_ = 0;

  dds::Participant participant_;
  dds::Writer<msg::MobileState> state_;
  dds::Writer<msg::NavigationStatus> nav_;
  dds::Writer<msg::WorldObstacles> world_;
  dds::Writer<msg::NavigationRequest> request_;
  dds::Writer<msg::Plan> plan_;
  dds::Writer<msg::StepStatus> step_writer_;
  dds::Writer<msg::Clock> clock_;
  dds::Reader<msg::LocalGoal> goal_reader_;
  dds::Reader<msg::Plan> plan_reader_;
  dds::Reader<msg::MissionStatus> status_reader_;
  dds::Reader<msg::StepStatus> step_reader_;
  dds::Reader<msg::TopologicalMap> map_reader_;
  dds::Reader<msg::StepAck> ack_reader_;
  dds::Reader<msg::Heartbeat> heartbeat_reader_;
};

}  // namespace fzm::conform
