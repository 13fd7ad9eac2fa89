#include "node.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <stdexcept>

#include "fzm/dds/lockstep_msg.hpp"

namespace fzm::navigator {

namespace topics = dds::topics;

namespace {

msg::NavState to_msg(NavState s) {
  switch (s) {
    case NavState::kIdle:
      return msg::NAV_IDLE;
    case NavState::kMoving:
      return msg::NAV_MOVING;
    case NavState::kArrived:
      return msg::NAV_ARRIVED;
    case NavState::kStuck:
      return msg::NAV_STUCK;
    case NavState::kEscaping:
      return msg::NAV_ESCAPING;
    case NavState::kStopped:
      return msg::NAV_STOPPED;
  }
  return msg::NAV_STOPPED;
}

// A step input's reader: the catalogue's QoS, no requested deadline, and
// best-effort when NodeOptions::best_effort_inputs says so (what
// dds::Reader's options cannot say). Samples go to the callback on the
// middleware's thread, as dds::Reader's do.
template <class T>
class InputReader final : public dds::ReaderBase {
 public:
  using Callback = std::function<void(const T&, const dds::SampleMeta&)>;
  InputReader(dds::Participant& participant, const dds::Topic<T>& topic, bool best_effort, Callback callback)
      : ReaderBase(participant, participant.topic(topic), qos_of(topic, best_effort), options()),
        callback_(std::move(callback)) {
    start(qos_of(topic, best_effort), options());
  }
  ~InputReader() override { stop(); }

 private:
  static dds::QosSpec qos_of(const dds::Topic<T>& topic, bool best_effort) {
    dds::QosSpec q = topic.spec.qos;
    if (best_effort) q.reliable = false;
    return q;
  }
  // No requested deadline (a reader may loosen the catalogue's; the
  // simulator's writers still offer it): Fast DDS re-arms a reader's
  // deadline timer on every sample, which wakes its event thread twice a
  // step on the way to the command. The navigator notices silence itself
  // (input_deadline_s, peer loss), and nothing read these readers' deadline
  // events. fzm-bench-navigator-loop, whole step / raw round trip at the
  // median, load average <= 2.6: 1.40-1.60x with the deadline, 1.26-1.37x
  // without (docs/measured.md, "Control loop over DDS"; under a heavier
  // load the difference is within the noise).
  static dds::EndpointOptions options() { return {.deadline = std::chrono::milliseconds(0)}; }
  void on_data(eprosima::fastdds::dds::DataReader& reader) override {
    T sample;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader.take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) callback_(sample, meta_of(info));
    }
  }
  Callback callback_;
};

}  // namespace

struct NavigatorNode::Robot {
  Robot(std::string robot_id, const NavigatorParams& params, const ControllerSet& controllers)
      : id(std::move(robot_id)), nav(params, controllers) {}
  std::string id;
  Navigator nav;
  std::optional<msg::MobileState> state;  // newest
  std::optional<msg::RangeScan> scan;     // newest
  std::optional<std::uint64_t> answered;  // newest step answered
  msg::DriveCommand last_command;         // the answer to `answered`
  msg::NavigationStatus last_status;
  std::optional<std::int64_t> previous_stamp_ns;
  std::optional<std::uint64_t> previous_step;
  bool pending = false;  // one of a step's two inputs is here, the other not yet
  Clock::time_point pending_since{};
  Clock::time_point last_input{};
  bool silent_stop_sent = false;
  std::optional<std::uint64_t> wait_reported;  // lockstep: the step whose missing inputs were logged
};

template <class F>
void NavigatorNode::guarded(F&& f) noexcept {
  // Nothing may escape a DDS callback.
  try {
    f();
  } catch (const std::exception& e) {
    ++counters_.callback_errors;
    spdlog::error("navigator: {}", e.what());
  } catch (...) {
    ++counters_.callback_errors;
    spdlog::error("navigator: unknown error in a callback");
  }
}

NavigatorNode::NavigatorNode(dds::Participant& participant, const NavigatorParams& params,
                             const ControllerSet& controllers, NodeOptions options,
                             app::ShutdownSignal* shutdown)
    : params_(params),
      controllers_(controllers),
      options_(std::move(options)),
      shutdown_(shutdown),
      ledger_(options_.lockstep_name),
      sim_watch_(
          std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options_.peer_timeout_s)),
          std::chrono::duration_cast<Clock::duration>(
              std::chrono::duration<double>(options_.peer_exit_after_s))) {
  command_ = std::make_unique<dds::Writer<msg::DriveCommand>>(participant, topics::kDriveCommand);
  status_ = std::make_unique<dds::Writer<msg::NavigationStatus>>(participant, topics::kNavStatus);
  // The writer exists whether or not the navigator tracks: the catalogue
  // names fzm-navigator its publisher, and a recording logger awaits one
  // writer per topic per process that the catalogue says writes it
  // (docs/logger.md). Without tracking it never writes (a reader's deadline
  // is per instance: nothing is missed).
  tracks_ = std::make_unique<dds::Writer<msg::TrackedObstacles>>(participant, topics::kTracks);
  ack_ = std::make_unique<dds::Writer<msg::StepAck>>(participant, topics::kStepAck);
  safety_ = std::make_unique<dds::Writer<msg::SafetyEvent>>(participant, topics::kSafetyEvent);
  goal_reader_ = std::make_unique<dds::Reader<msg::LocalGoal>>(
      participant, topics::kLocalGoal,
      [this](const msg::LocalGoal& g, const dds::SampleMeta&) { guarded([&] { on_goal(g); }); });
  clock_reader_ = std::make_unique<dds::Reader<msg::Clock>>(
      participant, topics::kClock,
      [this](const msg::Clock& c, const dds::SampleMeta& m) { guarded([&] { on_clock(c, m); }); });
  state_reader_ = std::make_unique<InputReader<msg::MobileState>>(
      participant, topics::kMobileState, options_.best_effort_inputs,
      [this](const msg::MobileState& s, const dds::SampleMeta& m) { guarded([&] { on_state(s, m); }); });
  scan_reader_ = std::make_unique<InputReader<msg::RangeScan>>(
      participant, topics::kRangeScan, options_.best_effort_inputs,
      [this](const msg::RangeScan& s, const dds::SampleMeta& m) { guarded([&] { on_scan(s, m); }); });
  heartbeat_reader_ = std::make_unique<dds::Reader<msg::Heartbeat>>(
      participant, topics::kHeartbeat,
      [this](const msg::Heartbeat&, const dds::SampleMeta& m) { guarded([&] { on_heartbeat(m); }); });
  description_reader_ = std::make_unique<dds::Reader<msg::RobotDescription>>(
      participant, topics::kRobotDescription, [this](const msg::RobotDescription& d, const dds::SampleMeta&) {
        guarded([&] { on_description(d); });
      });
}

NavigatorNode::~NavigatorNode() {
  // Readers first: no callback may run once the table and writers go.
  description_reader_.reset();
  heartbeat_reader_.reset();
  scan_reader_.reset();
  state_reader_.reset();
  clock_reader_.reset();
  goal_reader_.reset();
  safety_.reset();
  ack_.reset();
  tracks_.reset();
  status_.reset();
  command_.reset();
}

std::size_t NavigatorNode::robot_count() const {
  std::lock_guard lock(mutex_);
  return robots_.size();
}

std::size_t NavigatorNode::matched_inputs() const {
  return std::min(state_reader_->matched(), scan_reader_->matched());
}

NavigatorNode::Robot* NavigatorNode::robot_locked(std::string_view id) {
  if (!options_.robots.empty() && options_.robots.count(std::string(id)) == 0) return nullptr;
  auto it = robots_.find(id);
  if (it == robots_.end()) {
    const auto platform = platforms_.find(id);
    if (platform == platforms_.end()) {
      spdlog::info(
          "navigator: serving robot '{}' (no robot description yet: footprint_radius_m {:.3f} m "
          "from the parameters)",
          id, params_.footprint_radius_m);
      it = robots_.emplace(std::string(id), std::make_unique<Robot>(std::string(id), params_, controllers_))
               .first;
    } else {
      spdlog::info("navigator: serving robot '{}' (sensor ring {:.3f} m from its description)", id,
                   platform->second.sensor_ring_radius_m);
      const NavigatorParams described =
          for_platform(params_, platform->second, std::string(topics::kRobotDescription.spec.name));
      it = robots_.emplace(std::string(id), std::make_unique<Robot>(std::string(id), described, controllers_))
               .first;
    }
  }
  return it->second.get();
}

void NavigatorNode::on_description(const msg::RobotDescription& d) {
  if (d.kind() != msg::ROBOT_MOBILE) return;
  std::lock_guard lock(mutex_);
  const std::string id = d.id().to_string();
  if (!serves(id)) return;
  const PlatformDescription platform{d.mobile().sensors().ring_radius_m()};
  // Checked here, so a bad description is refused once, not at every state.
  (void)for_platform(params_, platform, std::string(topics::kRobotDescription.spec.name));
  platforms_[id] = platform;
  if (differs(params_, platform)) {
    spdlog::info("navigator: {}: its description's sensor ring is {:.3f} m (the parameters say {:.3f} m)", id,
                 platform.sensor_ring_radius_m, params_.footprint_radius_m);
  }
  if (robots_.count(id) != 0) {
    // A served robot keeps what it started with: its maps and behaviours
    // were built for that radius, and which step a change took effect at
    // would depend on delivery. fzm-sim publishes descriptions before step 0.
    spdlog::warn("navigator: {}: its description came after its first state; it is used from the next start",
                 id);
  }
}

bool NavigatorNode::serves(std::string_view id) const {
  return options_.robots.empty() || options_.robots.count(std::string(id)) != 0;
}

void NavigatorNode::on_goal(const msg::LocalGoal& g) {
  std::lock_guard lock(mutex_);
  if (!serves(g.robot_id().c_str())) return;
  // Held until the step whose manifest covers it: which step a goal starts
  // from must not depend on when DDS delivered it.
  goals_.push(g, topics::kLocalGoal.spec.name, g.robot_id().to_string(), dds::from_msg(g.origin()));
  const auto now = Clock::now();
  for (auto& [id, r] : robots_)
    if (r->pending) try_step_locked(*r, now);
}

void NavigatorNode::apply_goal_locked(const msg::LocalGoal& g) {
  Robot* r = robot_locked(g.robot_id().c_str());
  if (!r) return;
  if (!g.active()) {
    r->nav.clear_goal();
    spdlog::info("navigator: {}: goal {} cancelled", r->id, g.goal_id());
    return;
  }
  Goal goal;
  goal.id = g.goal_id();
  goal.x_m = g.position().x_m();
  goal.y_m = g.position().y_m();
  goal.tolerance_m = g.tolerance_m();
  goal.max_speed_mps = g.max_speed_mps();
  goal.stop_at_goal = g.stop_at_goal();
  if (!std::isfinite(goal.x_m) || !std::isfinite(goal.y_m)) {
    spdlog::warn("navigator: {}: goal {} with a non-finite position ignored", r->id, goal.id);
    return;
  }
  r->nav.set_goal(goal);
  spdlog::info("navigator: {}: goal {} at ({:.3f}, {:.3f}), tolerance {:.2f} m", r->id, goal.id, goal.x_m,
               goal.y_m, goal.tolerance_m);
}

void NavigatorNode::on_clock(const msg::Clock& c, const dds::SampleMeta& meta) {
  if (c.dt_s() > 0.0 && std::isfinite(c.dt_s())) dt_s_.store(c.dt_s());
  {
    std::lock_guard lock(mutex_);
    clock_step_ = c.step();
    manifest_ = dds::manifest_of(c);
    const auto now = Clock::now();
    heard_sim_locked(meta, now);
    for (auto& [id, r] : robots_)
      if (r->pending) try_step_locked(*r, now);
  }
  if (!c.running() && options_.exit_on_clock_end && shutdown_) {
    spdlog::info("navigator: the clock stopped at step {}: exiting", c.step());
    shutdown_->request();
  }
}

void NavigatorNode::on_state(const msg::MobileState& s, const dds::SampleMeta& meta) {
  std::lock_guard lock(mutex_);
  heard_sim_locked(meta, Clock::now());
  Robot* r = robot_locked(s.robot_id().c_str());
  if (!r) return;
  r->state = s;
  if (s.origin().writer().size() != 0) protocol_ = true;
  try_step_locked(*r, Clock::now());
}

void NavigatorNode::on_scan(const msg::RangeScan& s, const dds::SampleMeta& meta) {
  std::lock_guard lock(mutex_);
  heard_sim_locked(meta, Clock::now());
  Robot* r = robot_locked(s.robot_id().c_str());
  if (!r) return;
  r->scan = s;
  try_step_locked(*r, Clock::now());
}

void NavigatorNode::try_step_locked(Robot& r, Clock::time_point now) {
  r.last_input = now;
  r.silent_stop_sent = false;
  const bool both = r.state && r.scan && r.state->step() == r.scan->step();
  if (!both) {
    const std::uint64_t newest = std::max(r.state ? r.state->step() : 0, r.scan ? r.scan->step() : 0);
    if (!r.answered || newest > *r.answered) {
      if (!r.pending) r.pending_since = now;
      r.pending = true;
    }
    return;
  }
  const std::uint64_t step = r.scan->step();
  if (r.answered && step == *r.answered) {
    // The simulator sends a step again while it waits (a lost or late
    // answer): answer it again, identically.
    if (!command_->write(r.last_command)) ++counters_.write_failures;
    if (!status_->write(r.last_status)) ++counters_.write_failures;
    ++counters_.repeats;
    acknowledge_locked(step);
    return;
  }
  if (r.answered && step < *r.answered) return;  // older than the newest answer
  if (r.state->origin().writer().size() != 0) {
    // A simulator that speaks the lockstep protocol: step k is answered
    // with step k's clock in, and every goal its manifest names.
    const bool clock_in = clock_step_ && *clock_step_ >= step;
    const auto reads = [this](std::string_view topic, std::string_view key) {
      return topic == topics::kLocalGoal.spec.name && serves(key);
    };
    if (!clock_in || (*clock_step_ == step && !goals_.missing(manifest_, reads).empty())) {
      if (!r.pending) r.pending_since = now;
      r.pending = true;
      return;
    }
  }
  r.pending = false;
  for (const msg::LocalGoal& g : manifest_.active() ? goals_.release(manifest_) : goals_.release_all())
    apply_goal_locked(g);

  const msg::MobileState& st = *r.state;
  const msg::RangeScan& sc = *r.scan;
  double dt = dt_s_.load();
  if (!(dt > 0.0) && r.previous_stamp_ns && r.previous_step && step > *r.previous_step) {
    dt = static_cast<double>(st.stamp_ns() - *r.previous_stamp_ns) * 1e-9 /
         static_cast<double>(step - *r.previous_step);
  }
  r.previous_stamp_ns = st.stamp_ns();
  r.previous_step = step;

  StepInput in;
  in.step = step;
  in.time_s = static_cast<double>(st.stamp_ns()) * 1e-9;
  in.dt_s = dt;
  // No lockstep origin: a live clock, which must never wait on a search.
  in.realtime = st.origin().writer().size() == 0;
  in.x_m = st.pose().x_m();
  in.y_m = st.pose().y_m();
  in.heading_rad = st.pose().theta_rad();
  in.speed_mps = st.speed_mps();
  in.scan.angle_min_rad = sc.angle_min_rad();
  in.scan.angle_increment_rad = sc.angle_increment_rad();
  in.scan.range_min_m = sc.range_min_m();
  in.scan.range_max_m = sc.range_max_m();
  in.scan.ranges_m = std::span<const float>(sc.ranges_m().data(), sc.ranges_m().size());
  const StepOutput out = r.nav.step(in);
  publish_locked(r, step, sc.stamp_ns(), out);
  if (r.nav.tracker() != nullptr) publish_tracks_locked(r, step, sc.stamp_ns(), *r.nav.tracker());
  ++counters_.steps;
  acknowledge_locked(step);
}

void NavigatorNode::acknowledge_locked(std::uint64_t step) {
  if (!manifest_.active() || clock_step_ != step) return;
  for (const lockstep::Mark& m : manifest_.marks()) {
    if (m.writer != lockstep::kSimulator || m.topic != topics::kMobileState.spec.name || !serves(m.key))
      continue;
    const auto it = robots_.find(m.key);
    if (it == robots_.end() || it->second->answered != step) return;
  }
  if (!ack_->write(dds::step_ack(ledger_, step))) ++counters_.write_failures;
}

void NavigatorNode::publish_locked(Robot& r, std::uint64_t step, std::int64_t stamp_ns, const StepOutput& out,
                                   bool remember) {
  r.answered = step;
  msg::DriveCommand cmd;
  cmd.robot_id(r.id);
  cmd.step(step);
  cmd.stamp_ns(stamp_ns);
  cmd.delta_heading_rad(out.delta_heading_rad);
  cmd.delta_speed_mps(out.delta_speed_mps);
  cmd.valid_for_s(params_.command_valid_for_s);
  if (!command_->write(cmd)) ++counters_.write_failures;
  if (remember) r.last_command = cmd;

  msg::NavigationStatus status;
  status.robot_id(r.id);
  status.step(step);
  status.stamp_ns(stamp_ns);
  status.goal_id(out.goal_id);
  status.state(to_msg(out.state));
  status.distance_to_goal_m(out.distance_to_goal_m);
  status.nearest_obstacle_m(out.nearest_obstacle_m);
  if (manifest_.active()) status.origin(dds::to_msg(ledger_.stamp(topics::kNavStatus.spec.name, r.id, step)));
  if (!status_->write(status)) ++counters_.write_failures;
  if (remember) r.last_status = status;
}

void NavigatorNode::publish_tracks_locked(const Robot& r, std::uint64_t step, std::int64_t stamp_ns,
                                          const Tracker& tracker) {
  msg::TrackedObstacles out;
  out.robot_id(r.id);
  out.step(step);
  out.stamp_ns(stamp_ns);
  for (const Track& t : tracker.tracks()) {
    if (!t.confirmed) continue;  // a birth not yet seen again is noise, not an obstacle
    msg::TrackedObstacle o;
    o.id(t.id);
    o.position().x_m(t.position.x());
    o.position().y_m(t.position.y());
    o.vx_mps(t.velocity.x());
    o.vy_mps(t.velocity.y());
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) o.covariance().push_back(t.covariance(i, j));
    o.moving(t.moving);
    o.size_m(t.size_bound_m);
    o.last_seen_s(t.last_seen_s);
    out.tracks().push_back(std::move(o));
  }
  // No lockstep origin: no process takes the tracks as an input of a step,
  // and a mark in the step's acknowledgement would have fzm-sim wait for a
  // sample it does not read (docs/sim.md, "Lockstep").
  if (!tracks_->write(out)) ++counters_.write_failures;
}

namespace {
dds::GuidPrefix prefix_of(const dds::SampleMeta& meta) {
  dds::GuidPrefix p{};
  std::copy_n(meta.writer_guid.begin(), p.size(), p.begin());
  return p;
}
std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}
}  // namespace

void NavigatorNode::heard_sim_locked(const dds::SampleMeta& meta, Clock::time_point now) {
  sim_participant_ = prefix_of(meta);
  if (sim_watch_.heard(now) != app::PeerWatch::Change::kBack) return;
  spdlog::info("navigator: fzm-sim is back: resuming");
  for (const auto& [id, r] : robots_)
    publish_safety_locked(*r, msg::SAFETY_PEER_RESUMED, "fzm-sim heard again", 0.0);
}

void NavigatorNode::on_heartbeat(const dds::SampleMeta& meta) {
  // The simulator's heartbeat (its own 2 Hz thread): alive, even while a
  // lockstep step waits on someone else or takes long to compute.
  // Only under a lockstep clock, where a live simulator may legitimately be
  // silent; in real time a simulator that does not step is lost, even if
  // its process still beats.
  std::lock_guard lock(mutex_);
  if (manifest_.active() && sim_participant_ && prefix_of(meta) == *sim_participant_)
    heard_sim_locked(meta, Clock::now());
}

void NavigatorNode::publish_safety_locked(const Robot& r, msg::SafetyEventKind kind,
                                          const std::string& reason, double since_s) {
  msg::SafetyEvent e;
  e.source("fzm-navigator");
  e.subject("robot/" + r.id);
  e.kind(kind);
  e.step(r.state ? r.state->step() : 0);
  e.stamp_ns(r.state ? r.state->stamp_ns() : 0);
  e.wall_ns(wall_ns());
  e.speed(r.state ? r.state->speed_mps() : 0.0);
  e.since_s(since_s);
  e.reason(reason.substr(0, 256));
  if (!safety_->write(e)) ++counters_.write_failures;
}

void NavigatorNode::poll_peer_locked(Clock::time_point now) {
  const auto change = sim_watch_.poll(now);
  if (change == app::PeerWatch::Change::kLost) {
    ++counters_.peer_lost;
    const double silent = sim_watch_.silent_s(now);
    char reason[160];
    std::snprintf(reason, sizeof reason, "fzm-sim silent for %.2f s (no clock, state, scan or heartbeat)",
                  silent);
    spdlog::warn("navigator: {}: every robot STOPPED", reason);
    for (auto& [id, rp] : robots_) {
      Robot& r = *rp;
      if (!r.answered) continue;
      if (!manifest_.active()) {
        // Real time: a stop command too (a driver that is still there obeys it).
        publish_locked(r, *r.answered, r.scan ? r.scan->stamp_ns() : 0,
                       r.nav.stop(r.state ? r.state->speed_mps() : 0.0), false);
      } else {
        // Lockstep: the status only, unstamped (no origin): no command that
        // could answer a step, nothing a live simulator's hash would see.
        msg::NavigationStatus st = r.last_status;
        st.origin(msg::LockstepOrigin{});
        st.state(msg::NAV_STOPPED);
        if (!status_->write(st)) ++counters_.write_failures;
      }
      publish_safety_locked(r, msg::SAFETY_PEER_SILENT, reason, silent);
    }
  } else if (change == app::PeerWatch::Change::kGiveUp && options_.exit_on_clock_end && shutdown_) {
    spdlog::error("navigator: fzm-sim silent for {:.2f} s: exiting (status {})", sim_watch_.silent_s(now),
                  app::kExitPeerLost);
    exit_code_.store(app::kExitPeerLost);
    shutdown_->request();
  }
}

void NavigatorNode::poll(Clock::time_point now) {
  std::lock_guard lock(mutex_);
  poll_peer_locked(now);
  // In lockstep simulated time stands still while the simulator waits, and
  // the simulator itself counts a silent controller: a wall-clock stop would
  // only make the run depend on how loaded the machine is.
  if (manifest_.active() || protocol_) {
    report_waits_locked(now);
    return;
  }
  const auto deadline =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(params_.input_deadline_s));
  for (auto& [id, rp] : robots_) {
    Robot& r = *rp;
    const double speed = r.state ? r.state->speed_mps() : 0.0;
    if (r.pending && now - r.pending_since >= deadline) {
      // Half a step's inputs: answer that step with a stop rather than not at all.
      const std::uint64_t step = std::max(r.state ? r.state->step() : 0, r.scan ? r.scan->step() : 0);
      const std::int64_t stamp = r.scan && r.scan->step() == step ? r.scan->stamp_ns() : r.state->stamp_ns();
      r.pending = false;
      publish_locked(r, step, stamp, r.nav.stop(speed));
      ++counters_.late_stops;
      spdlog::warn("navigator: {}: step {} incomplete after {:.2f} s: stop", id, step,
                   params_.input_deadline_s);
    } else if (r.answered && !r.silent_stop_sent && now - r.last_input >= deadline) {
      r.silent_stop_sent = true;
      publish_locked(r, *r.answered, r.scan ? r.scan->stamp_ns() : 0, r.nav.stop(speed), false);
      ++counters_.silence_stops;
      spdlog::warn("navigator: {}: inputs silent for {:.2f} s: stop", id, params_.input_deadline_s);
    }
  }
}

void NavigatorNode::report_waits_locked(Clock::time_point now) {
  // The simulator names only who did not answer; this says why, once per
  // step: which of the step's inputs have not come, and how many writers
  // the reader of each matches (0: the two processes never matched).
  for (auto& [id, rp] : robots_) {
    Robot& r = *rp;
    if (!r.pending || now - r.pending_since < lockstep::kReportMissingAfter) continue;
    const std::uint64_t step = std::max(r.state ? r.state->step() : 0, r.scan ? r.scan->step() : 0);
    if (r.wait_reported == step) continue;
    r.wait_reported = step;
    std::string what;
    const auto add = [&what](const std::string& item) { what += (what.empty() ? "" : ", ") + item; };
    if (!r.state || r.state->step() != step)
      add(fmt::format("{} of step {} (this reader matches {} writer(s))", topics::kMobileState.spec.name,
                      step, state_reader_->matched()));
    if (!r.scan || r.scan->step() != step)
      add(fmt::format("{} of step {} (this reader matches {} writer(s))", topics::kRangeScan.spec.name, step,
                      scan_reader_->matched()));
    if (!clock_step_ || *clock_step_ < step)
      add(fmt::format("{} of step {} (this reader matches {} writer(s))", topics::kClock.spec.name, step,
                      clock_reader_->matched()));
    const auto reads = [this, &id](std::string_view topic, std::string_view key) {
      return topic == topics::kLocalGoal.spec.name && key == id;
    };
    if (const auto missing = goals_.missing(manifest_, reads); !missing.empty())
      add(lockstep::describe_missing(missing, [this](std::string_view) { return goal_reader_->matched(); }));
    const std::chrono::duration<double> waited = now - r.pending_since;
    spdlog::warn("navigator: {}: step {}: still waiting after {:.1f} s for {}", id, step, waited.count(),
                 what.empty() ? std::string("its answer to be due") : what);
  }
}

bool inputs_best_effort(std::string_view inputs, bool loopback_only) {
  if (inputs == "best-effort") return true;
  if (inputs == "reliable") return false;
  if (inputs == "auto") return loopback_only;
  throw std::invalid_argument("--inputs: '" + std::string(inputs) + "' is not auto, reliable or best-effort");
}

}  // namespace fzm::navigator
