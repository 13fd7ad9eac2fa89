// cyclone-navigator: an example replacement for fzm-navigator, written
// against Cyclone DDS's C API (0.10) instead of Fast DDS, with types that
// Cyclone's own IDL compiler generated from fuzzymotion's idl/*.idl
// (`idlc -x final`).
//
// It is a TEMPLATE: the driving is deliberately simple (turn toward the goal
// in proportion to the heading error, turn away from and slow down for the
// nearest obstacle inside a small cylinder, stop at the goal). Everything
// else -- topics, QoS, keys, the step protocol, the lockstep stamps and
// acknowledgements, deadlines, heartbeats, peer loss, the exit on the last
// clock -- is what any replacement of fzm-navigator must do on the wire
// (docs/navigator.md "Contract", docs/sim.md "Lockstep protocol"). Replace
// `drive()` with your own controller and keep the rest.
//
// One thread: a waitset wakes the loop when a reader has data, or every
// 20 ms for the wall-clock checks (input deadline, peer loss, heartbeat).
// Nothing is shared between threads, so there is no lock anywhere.
//
// Read README.md beside this file first.

#include <dds/dds.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <vector>

// Generated at build time by idlc from the project's idl/ (never edited).
#include "description.h"
#include "mobile.h"
#include "sim.h"
#include "system.h"

#ifndef FZM_CYCLONE_CONFIG
#define FZM_CYCLONE_CONFIG ""  // the build sets it to cyclonedds.xml beside this file
#endif

namespace {

using SteadyClock = std::chrono::steady_clock;
constexpr double kInf = std::numeric_limits<double>::infinity();

// --------------------------------------------------------------- options

struct Options {
  std::optional<int> domain;                // --domain, else $FZM_DOMAIN, else 0
  std::set<std::string> robots;             // --robot (repeatable); empty: every robot seen
  bool exit_on_clock_end = false;           // --exit-on-clock-end
  std::string lockstep_name = "navigator";  // what the scenario's `lockstep: {participants}` lists
  std::string name = "cyclone-navigator";   // heartbeat name
  std::string cyclone_config = FZM_CYCLONE_CONFIG;
  double input_deadline_s = 0.5;    // wall clock, only without the lockstep protocol
  double peer_timeout_s = 1.5;      // fzm-sim silent this long: every robot NAV_STOPPED
  double peer_exit_after_s = 5.0;   // ... and with --exit-on-clock-end, exit status 3
  double scan_radius_m = 1.5;       // the scan cylinder, as clearance from the sensor ring
  double valid_for_s = 0.5;         // DriveCommand.valid_for_s
  double command_deadline_s = 2.0;  // offered on drive_cmd: the contract's 2 s
  bool verbose = false;
};

void print_help(std::FILE* out) {
  std::fprintf(out,
               "cyclone-navigator: an example fzm-navigator replacement on Cyclone DDS (a template)\n"
               "Usage: cyclone-navigator [options]\n"
               "  --domain ID            DDS domain id (default: $FZM_DOMAIN, else 0)\n"
               "  --robot ID             serve only this robot (repeatable; default: every robot seen)\n"
               "  --exit-on-clock-end    exit when fzm/sim/clock says running = false\n"
               "  --lockstep-name NAME   name in the lockstep protocol (default: navigator)\n"
               "  --name NAME            heartbeat name (default: cyclone-navigator)\n"
               "  --input-deadline S     wall-clock seconds for a step's state + scan, without the\n"
               "                         lockstep protocol (default: 0.5)\n"
               "  --peer-timeout S       fzm-sim silent this long: NAV_STOPPED (default: 1.5)\n"
               "  --peer-exit-after S    ... and with --exit-on-clock-end exit 3 (default: 5)\n"
               "  --scan-radius M        scan cylinder, clearance from the ring (default: 1.5)\n"
               "  --command-deadline S   deadline offered on fzm/mobile/drive_cmd (default: 2, the\n"
               "                         contract's; a longer one breaks the contract: for the tests)\n"
               "  --cyclone-config FILE  Cyclone XML used when CYCLONEDDS_URI is unset\n"
               "                         (default: %s)\n"
               "  -v, --verbose          log every goal and state change\n"
               "  -h, --help             this text\n"
               "Exit status: 0 clean end (signal or last clock), 1 DDS error, 2 bad option,\n"
               "3 fzm-sim silent for --peer-exit-after under --exit-on-clock-end.\n",
               FZM_CYCLONE_CONFIG);
}

// Returns 0 to run, -1 after --help, 2 on a bad option.
int parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* what) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "cyclone-navigator: %s needs a value\n", what);
        return nullptr;
      }
      return argv[++i];
    };
    auto number = [&](const char* what, double& out, double min) {
      const char* v = value(what);
      if (!v) return false;
      char* end = nullptr;
      out = std::strtod(v, &end);
      if (end == v || *end != '\0' || !std::isfinite(out) || out < min) {
        std::fprintf(stderr, "cyclone-navigator: %s: '%s' is not a number >= %g\n", what, v, min);
        return false;
      }
      return true;
    };
    if (a == "-h" || a == "--help") {
      print_help(stdout);
      return -1;
    } else if (a == "--domain") {
      double d = 0;
      if (!number("--domain", d, 0) || d > 232 || d != std::floor(d)) return 2;
      o.domain = static_cast<int>(d);
    } else if (a == "--robot") {
      const char* v = value("--robot");
      if (!v) return 2;
      o.robots.insert(v);
    } else if (a == "--exit-on-clock-end") {
      o.exit_on_clock_end = true;
    } else if (a == "--lockstep-name" || a == "--name" || a == "--cyclone-config") {
      const char* v = value(a.c_str());
      if (!v) return 2;
      (a == "--name" ? o.name : a == "--lockstep-name" ? o.lockstep_name : o.cyclone_config) = v;
    } else if (a == "--input-deadline") {
      if (!number("--input-deadline", o.input_deadline_s, 1e-3)) return 2;
    } else if (a == "--peer-timeout") {
      if (!number("--peer-timeout", o.peer_timeout_s, 1e-3)) return 2;
    } else if (a == "--peer-exit-after") {
      if (!number("--peer-exit-after", o.peer_exit_after_s, 1e-3)) return 2;
    } else if (a == "--scan-radius") {
      if (!number("--scan-radius", o.scan_radius_m, 1e-3)) return 2;
    } else if (a == "--command-deadline") {
      if (!number("--command-deadline", o.command_deadline_s, 1e-3)) return 2;
    } else if (a == "-v" || a == "--verbose") {
      o.verbose = true;
    } else {
      std::fprintf(stderr, "cyclone-navigator: unknown option '%s' (--help lists them)\n", a.c_str());
      return 2;
    }
  }
  o.peer_exit_after_s = std::max(o.peer_exit_after_s, o.peer_timeout_s);
  if (!o.domain) {
    // The same rule as every fzm process (common/dds domain.hpp).
    if (const char* env = std::getenv("FZM_DOMAIN"); env && *env) {
      char* end = nullptr;
      const long d = std::strtol(env, &end, 10);
      if (*end != '\0' || d < 0 || d > 232) {
        std::fprintf(stderr, "cyclone-navigator: FZM_DOMAIN='%s' is not a domain id in [0, 232]\n", env);
        return 2;
      }
      o.domain = static_cast<int>(d);
    } else {
      o.domain = 0;
    }
  }
  return 0;
}

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) {
  g_stop = 1;
}

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

double wrap(double a) {  // to (-pi, pi]
  a = std::remainder(a, 2 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2 * std::numbers::pi : a;
}

template <std::size_t N>
void copy_str(char (&dst)[N], const std::string& src) {
  std::snprintf(dst, N, "%s", src.c_str());
}

// ------------------------------------------------------------------- QoS
// The project's QoS catalogue (common/contract/include/fzm/contract/qos.hpp)
// in Cyclone terms. A reader's request must be met by the writer's offer
// (DDS's request/offered rules), so copy these exactly.

struct QosSpec {
  bool transient_local;
  std::int32_t depth;
  dds_duration_t deadline;  // 0: none
  dds_duration_t lease;     // 0: infinite
};
constexpr QosSpec kStream{false, 1, DDS_SECS(2), 0};   // state, scan
constexpr QosSpec kStatus{true, 1, DDS_SECS(2), 0};    // fzm/nav/status: latched stream
constexpr QosSpec kCommand{false, 1, DDS_SECS(2), 0};  // drive_cmd, step_ack
constexpr QosSpec kLatched{true, 1, 0, 0};             // goal, clock, robot description
constexpr QosSpec kEvent{true, 256, 0, 0};             // safety events
constexpr QosSpec kHeartbeat{false, 1, DDS_MSECS(1500), DDS_SECS(1)};

dds_qos_t* make_qos(const QosSpec& s) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(q, s.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, s.depth);
  if (s.deadline > 0) dds_qset_deadline(q, s.deadline);
  if (s.lease > 0) dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, s.lease);
  return q;
}

// ------------------------------------------------------------ the driving
// Replace this part with your controller. It sees one robot's step and
// returns the change of heading and of speed for that step.

struct Platform {  // fzm/sim/robot_description (or the default until it comes)
  double max_speed_mps = 0.5;
};

struct Goal {
  std::uint32_t id = 0;
  double x = 0, y = 0, tolerance = 0.2, max_speed = 0.0;
  bool stop_at_goal = true;
};

struct Scan {
  std::uint64_t step = 0;
  std::int64_t stamp_ns = 0;
  double angle_min = 0, angle_increment = 0;
  std::vector<float> ranges;
};

struct Decision {
  double delta_heading = 0, delta_speed = 0;
  fzm_msg_NavState state = fzm_msg_NAV_IDLE;
  double distance_to_goal = 0;  // 0 without a goal (what fzm-navigator sends too)
  double nearest = kInf;        // nearest reading inside the cylinder; +inf: none
};

Decision drive(const fzm_msg_MobileState& st, const Scan& sc, const std::optional<Goal>& goal, bool& arrived,
               const Platform& p, double dt, double scan_radius) {
  Decision d;
  const double v = std::isfinite(st.speed_mps) ? st.speed_mps : 0.0;
  // Not clamped to the robot's acceleration and turn rate: fzm-sim saturates
  // both itself (docs/sim.md, "The model"). Clamping here with limits from
  // fzm/sim/robot_description would make the answer depend on whether that
  // latched sample had arrived yet -- not reproducible in lockstep, whose
  // manifest does not cover descriptions. Only |delta heading| > pi, NaN, or
  // |delta speed| > the speed range would be refused.
  const double max_dh = std::min(std::numbers::pi, 4.0 * dt);
  // The scan: beam i at angle_min + i * increment from the direction of
  // travel (CCW +); a range is the clearance from the ring, +inf: no return.
  double front = kInf, front_angle = 0;  // nearest in the frontal half (|gamma| <= 100 deg)
  for (std::size_t i = 0; i < sc.ranges.size(); ++i) {
    const double r = sc.ranges[i];
    if (!(r <= scan_radius)) continue;  // outside the cylinder (or +inf / NaN)
    const double g = wrap(sc.angle_min + static_cast<double>(i) * sc.angle_increment);
    d.nearest = std::min(d.nearest, r);
    if (std::abs(g) <= 100.0 * std::numbers::pi / 180 && r < front) {
      front = r;
      front_angle = g;
    }
  }
  if (!goal) {  // no goal: NAV_IDLE, brake (the robot's own deceleration limit applies)
    d.delta_speed = -std::max(v, 0.0);
    return d;
  }
  const double dx = goal->x - st.pose.x_m, dy = goal->y - st.pose.y_m;
  d.distance_to_goal = std::hypot(dx, dy);
  if (d.distance_to_goal <= goal->tolerance) arrived = true;  // latched per goal
  if (arrived) {
    d.state = fzm_msg_NAV_ARRIVED;
    d.delta_speed = goal->stop_at_goal ? -std::max(v, 0.0) : 0.0;  // the robot's own limit brakes
    return d;
  }
  d.state = fzm_msg_NAV_MOVING;
  // Steering: toward the goal, proportional to the heading error ...
  const double error = wrap(std::atan2(dy, dx) - st.pose.theta_rad);  // > 0: goal on the left
  double rate = 1.5 * error;
  // ... plus a turn away from the nearest frontal obstacle, the stronger the
  // closer (dead ahead: to the left).
  double closeness = 0;
  if (std::isfinite(front)) {
    closeness = 1.0 - front / scan_radius;
    const double away = front_angle > 1e-3 ? -1.0 : 1.0;
    rate += away * 4.0 * closeness;
  }
  d.delta_heading = std::clamp(rate * dt, -max_dh, max_dh);
  // Speed: the goal's limit (the description's only for a goal without
  // one), slower near the goal, on a large heading error and near an
  // obstacle ahead.
  const double limit = goal->max_speed > 0 ? goal->max_speed : p.max_speed_mps;
  double target = std::min(limit, 0.6 * d.distance_to_goal);
  target *= 1.0 - 0.6 * std::abs(error) / std::numbers::pi;
  if (std::isfinite(front)) {
    const double ahead = std::cos(front_angle);  // obstacles to the side slow less
    target *= std::clamp(1.0 - ahead * closeness * 1.3, 0.1, 1.0);
  }
  d.delta_speed = target - v;
  return d;
}

// ------------------------------------------------------ the DDS endpoints

// A robot the navigator serves: its newest inputs and its newest answer.
struct Robot {
  std::string id;
  std::optional<fzm_msg_MobileState> state;  // newest
  std::optional<Scan> scan;                  // newest
  std::optional<std::uint64_t> answered;     // newest step answered
  fzm_msg_DriveCommand last_command{};       // the answer to `answered` (a repeat gets it again)
  fzm_msg_NavigationStatus last_status{};
  std::uint64_t status_seq = 0;  // lockstep: origin.seq of its newest status
  bool pending = false;          // half a step is here
  SteadyClock::time_point pending_since{}, last_input{};
  bool silent_stop_sent = false;
  std::optional<Goal> goal;
  bool arrived = false;
};

struct Mark {  // one (writer, topic, key) -> newest seq of a lockstep manifest
  std::string writer, topic, key;
  std::uint64_t seq;
};

// A LocalGoal received and not yet used (the lockstep protocol holds it until
// the step whose manifest covers it).
struct HeldGoal {
  fzm_msg_LocalGoal goal;
  std::uint64_t arrival;
};

constexpr const char* kLocalGoal = "fzm/nav/local_goal";
constexpr const char* kNavStatus = "fzm/nav/status";
constexpr const char* kMobileState = "fzm/mobile/state";

class Navigator {
 public:
  explicit Navigator(const Options& o) : o_(o), peer_last_(std::nullopt) {}
  ~Navigator() {
    if (participant_ > 0) dds_delete(participant_);  // deletes every entity under it
  }
  Navigator(const Navigator&) = delete;
  Navigator& operator=(const Navigator&) = delete;

  int run();

 private:
  dds_entity_t topic(const dds_topic_descriptor_t* desc, const char* name, const QosSpec& q);
  dds_entity_t reader(const dds_topic_descriptor_t* desc, const char* name, const QosSpec& q);
  dds_entity_t writer(const dds_topic_descriptor_t* desc, const char* name, const QosSpec& q);
  static std::uint32_t matched_publications(dds_entity_t rd);
  static std::uint32_t matched_subscriptions(dds_entity_t wr);
  template <class T, class F>
  void take(dds_entity_t rd, F&& handle);
  dds_instance_handle_t participant_of(dds_entity_t rd, dds_instance_handle_t publication);

  bool serves(const std::string& id) const { return o_.robots.empty() || o_.robots.count(id) != 0; }
  Robot* robot(const std::string& id);
  void on_goal(const fzm_msg_LocalGoal& g);
  void on_clock(const fzm_msg_Clock& c, const dds_sample_info_t& info);
  void on_state(const fzm_msg_MobileState& s, const dds_sample_info_t& info);
  void on_scan(const fzm_msg_RangeScan& s, const dds_sample_info_t& info);
  void on_heartbeat(const dds_sample_info_t& info);
  void on_description(const fzm_msg_RobotDescription& d);
  void heard_sim(dds_entity_t rd, const dds_sample_info_t& info);
  void try_step(Robot& r);
  bool gated(const std::string& writer) const;
  std::optional<std::uint64_t> manifest_seq(const std::string& writer, const std::string& topic,
                                            const std::string& key) const;
  bool goals_missing() const;
  void release_goals();
  void apply_goal(const fzm_msg_LocalGoal& g);
  void publish(Robot& r, std::uint64_t step, std::int64_t stamp_ns, const Decision& d, bool remember);
  Decision stop(const Robot& r) const;
  void acknowledge(std::uint64_t step);
  void poll(SteadyClock::time_point now);
  void heartbeat(fzm_msg_ServiceState state);
  void safety(const Robot& r, fzm_msg_SafetyEventKind kind, const std::string& reason, double since_s);
  bool lockstep() const { return !participants_.empty() || !manifest_.empty(); }

  const Options& o_;
  dds_entity_t participant_ = 0;
  dds_entity_t goal_rd_ = 0, clock_rd_ = 0, state_rd_ = 0, scan_rd_ = 0, heartbeat_rd_ = 0,
               description_rd_ = 0;
  dds_entity_t command_wr_ = 0, status_wr_ = 0, ack_wr_ = 0, safety_wr_ = 0, heartbeat_wr_ = 0;

  std::map<std::string, Robot> robots_;
  std::map<std::string, Platform> platforms_;
  double dt_s_ = 0.05;  // until fzm/sim/clock tells
  bool exit_requested_ = false;
  int exit_code_ = 0;

  // The lockstep protocol's state (docs/sim.md): the newest clock's step,
  // participants and manifest; goals held until a manifest covers them.
  std::optional<std::uint64_t> clock_step_;
  std::vector<std::string> participants_;
  std::map<std::tuple<std::string, std::string, std::string>, std::uint64_t> manifest_;
  bool stamped_inputs_ = false;  // a state stamped by a lockstep simulator came
  std::vector<HeldGoal> held_goals_;
  std::map<std::pair<std::string, std::string>, std::uint64_t> goals_received_;  // (writer, key) -> seq
  std::uint64_t arrivals_ = 0;

  // Peer loss: fzm-sim is the participant that wrote the newest clock,
  // state or scan; its heartbeats count too under a lockstep clock.
  dds_instance_handle_t sim_participant_ = 0;
  std::map<std::pair<dds_entity_t, dds_instance_handle_t>, dds_instance_handle_t> participant_cache_;
  std::optional<SteadyClock::time_point> peer_last_;
  bool peer_lost_ = false, peer_gave_up_ = false;

  std::uint64_t heartbeat_seq_ = 0;
  fzm_msg_ServiceState heartbeat_state_ = fzm_msg_SERVICE_STARTING;
};

dds_entity_t Navigator::topic(const dds_topic_descriptor_t* desc, const char* name, const QosSpec& q) {
  dds_qos_t* qos = make_qos(q);
  const dds_entity_t t = dds_create_topic(participant_, desc, name, qos, nullptr);
  dds_delete_qos(qos);
  if (t < 0) std::fprintf(stderr, "cyclone-navigator: topic %s: %s\n", name, dds_strretcode(t));
  return t;
}

dds_entity_t Navigator::reader(const dds_topic_descriptor_t* desc, const char* name, const QosSpec& q) {
  const dds_entity_t t = topic(desc, name, q);
  if (t < 0) return t;
  dds_qos_t* qos = make_qos(q);
  const dds_entity_t rd = dds_create_reader(participant_, t, qos, nullptr);
  dds_delete_qos(qos);
  if (rd < 0) std::fprintf(stderr, "cyclone-navigator: reader %s: %s\n", name, dds_strretcode(rd));
  return rd;
}

dds_entity_t Navigator::writer(const dds_topic_descriptor_t* desc, const char* name, const QosSpec& q) {
  const dds_entity_t t = topic(desc, name, q);
  if (t < 0) return t;
  dds_qos_t* qos = make_qos(q);
  const dds_entity_t wr = dds_create_writer(participant_, t, qos, nullptr);
  dds_delete_qos(qos);
  if (wr < 0) std::fprintf(stderr, "cyclone-navigator: writer %s: %s\n", name, dds_strretcode(wr));
  return wr;
}

std::uint32_t Navigator::matched_publications(dds_entity_t rd) {
  dds_subscription_matched_status_t s{};
  return dds_get_subscription_matched_status(rd, &s) == DDS_RETCODE_OK ? s.current_count : 0;
}

std::uint32_t Navigator::matched_subscriptions(dds_entity_t wr) {
  dds_publication_matched_status_t s{};
  return dds_get_publication_matched_status(wr, &s) == DDS_RETCODE_OK ? s.current_count : 0;
}

// Takes every sample a reader holds (loaned, no copy) and hands each valid
// one to `handle`.
template <class T, class F>
void Navigator::take(dds_entity_t rd, F&& handle) {
  constexpr int kBatch = 16;
  void* samples[kBatch];
  dds_sample_info_t infos[kBatch];
  for (;;) {
    samples[0] = nullptr;
    const dds_return_t n = dds_take(rd, samples, infos, kBatch, kBatch);
    if (n <= 0) return;
    for (dds_return_t i = 0; i < n; ++i)
      if (infos[i].valid_data) handle(*static_cast<const T*>(samples[i]), infos[i]);
    dds_return_loan(rd, samples, n);
  }
}

// The participant that wrote a sample (to tell fzm-sim's heartbeat from the others).
dds_instance_handle_t Navigator::participant_of(dds_entity_t rd, dds_instance_handle_t publication) {
  const auto key = std::make_pair(rd, publication);
  if (const auto it = participant_cache_.find(key); it != participant_cache_.end()) return it->second;
  dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(rd, publication);
  if (!ep) return 0;
  const dds_instance_handle_t p = ep->participant_instance_handle;
  dds_builtintopic_free_endpoint(ep);
  return participant_cache_[key] = p;
}

Robot* Navigator::robot(const std::string& id) {
  if (!serves(id)) return nullptr;
  auto it = robots_.find(id);
  if (it == robots_.end()) {
    std::fprintf(stderr, "cyclone-navigator: serving robot '%s'\n", id.c_str());
    it = robots_.emplace(id, Robot{}).first;
    it->second.id = id;
  }
  return &it->second;
}

void Navigator::on_description(const fzm_msg_RobotDescription& d) {
  if (d.kind != fzm_msg_ROBOT_MOBILE || !serves(d.id)) return;
  Platform p;
  // Also there: footprint and ring radius, acceleration, turn rate, the
  // sensors (docs/sim.md, "Robot description").
  if (d.mobile.max_speed_mps > 0) p.max_speed_mps = d.mobile.max_speed_mps;
  platforms_[d.id] = p;
}

// --- the lockstep manifest (docs/sim.md, "Lockstep protocol", 3 and 4)

// A sample from `writer` waits for a manifest that covers it when the writer
// is fzm-sim ("sim") or a named participant; unstamped samples never wait.
bool Navigator::gated(const std::string& writer) const {
  if (writer.empty() || !lockstep()) return false;
  return writer == "sim" ||
         std::find(participants_.begin(), participants_.end(), writer) != participants_.end();
}

std::optional<std::uint64_t> Navigator::manifest_seq(const std::string& writer, const std::string& topic,
                                                     const std::string& key) const {
  const auto it = manifest_.find({writer, topic, key});
  if (it == manifest_.end()) return std::nullopt;
  return it->second;
}

// A goal the clock's manifest names (for a robot served here) has not come yet.
bool Navigator::goals_missing() const {
  for (const auto& [wtk, seq] : manifest_) {
    const auto& [writer, topic, key] = wtk;
    if (topic != kLocalGoal || !serves(key)) continue;
    const auto it = goals_received_.find({writer, key});
    if (it == goals_received_.end() || it->second < seq) return true;
  }
  return false;
}

void Navigator::on_goal(const fzm_msg_LocalGoal& g) {
  if (!serves(g.robot_id)) return;
  // A seq not above the newest received from this writer and key is a repeat.
  auto& newest = goals_received_[{g.origin.writer, g.robot_id}];
  if (g.origin.seq != 0 && g.origin.seq <= newest) return;
  newest = std::max(newest, g.origin.seq);
  held_goals_.push_back({g, arrivals_++});
  for (auto& [id, r] : robots_)
    if (r.pending) try_step(r);
}

// Applies, in the protocol's canonical order, every held goal the manifest
// covers (without the protocol: every held goal, as it came).
void Navigator::release_goals() {
  std::vector<HeldGoal> now, later;
  for (HeldGoal& h : held_goals_) {
    const std::string writer = h.goal.origin.writer;
    bool covered = !gated(writer) || h.goal.origin.seq == 0;
    if (!covered) {
      const auto s = manifest_seq(writer, kLocalGoal, h.goal.robot_id);
      covered = s && h.goal.origin.seq <= *s;
    }
    (covered ? now : later).push_back(h);
  }
  held_goals_ = std::move(later);
  // Stamped first by (producing step, writer, key, seq), then the others as they came.
  const auto order = [this](const HeldGoal& h) {
    const bool stamped = gated(h.goal.origin.writer) && h.goal.origin.seq != 0;
    return stamped ? std::make_tuple(false, h.goal.origin.step, std::string(h.goal.origin.writer),
                                     std::string(h.goal.robot_id), h.goal.origin.seq, std::uint64_t{0})
                   : std::make_tuple(true, std::uint64_t{0}, std::string(), std::string(), std::uint64_t{0},
                                     h.arrival);
  };
  std::stable_sort(now.begin(), now.end(),
                   [&](const HeldGoal& a, const HeldGoal& b) { return order(a) < order(b); });
  // The goal topic keeps one sample per writer and key: of a writer's stamped
  // goals for one robot only the newest counts (an older one may never have
  // reached another reader).
  std::map<std::pair<std::string, std::string>, std::uint64_t> newest;
  for (const HeldGoal& h : now)
    if (h.goal.origin.seq != 0) {
      auto& s = newest[{h.goal.origin.writer, h.goal.robot_id}];
      s = std::max(s, h.goal.origin.seq);
    }
  for (const HeldGoal& h : now) {
    if (h.goal.origin.seq != 0 && h.goal.origin.seq < newest[{h.goal.origin.writer, h.goal.robot_id}])
      continue;
    apply_goal(h.goal);
  }
}

void Navigator::apply_goal(const fzm_msg_LocalGoal& g) {
  Robot* r = robot(g.robot_id);
  if (!r) return;
  if (!g.active) {
    r->goal.reset();
    if (o_.verbose)
      std::fprintf(stderr, "cyclone-navigator: %s: goal %u cancelled\n", r->id.c_str(), g.goal_id);
    return;
  }
  if (!std::isfinite(g.position.x_m) || !std::isfinite(g.position.y_m)) return;
  const bool same = r->goal && r->goal->id == g.goal_id;
  Goal goal;
  goal.id = g.goal_id;
  goal.x = g.position.x_m;
  goal.y = g.position.y_m;
  goal.tolerance = g.tolerance_m > 0 ? g.tolerance_m : 0.2;
  goal.max_speed = g.max_speed_mps;
  goal.stop_at_goal = g.stop_at_goal;
  r->goal = goal;
  if (!same) r->arrived = false;  // NAV_ARRIVED is latched per goal
  if (o_.verbose)
    std::fprintf(stderr, "cyclone-navigator: %s: goal %u at (%.3f, %.3f)\n", r->id.c_str(), g.goal_id, goal.x,
                 goal.y);
}

// --- inputs

void Navigator::heard_sim(dds_entity_t rd, const dds_sample_info_t& info) {
  sim_participant_ = participant_of(rd, info.publication_handle);
  peer_last_ = SteadyClock::now();
  if (peer_lost_) {
    peer_lost_ = peer_gave_up_ = false;
    std::fprintf(stderr, "cyclone-navigator: fzm-sim is back: resuming\n");
    for (const auto& [id, r] : robots_) safety(r, fzm_msg_SAFETY_PEER_RESUMED, "fzm-sim heard again", 0.0);
  }
}

void Navigator::on_heartbeat(const dds_sample_info_t& info) {
  // fzm-sim's heartbeats (same participant as its states) keep it alive while
  // a lockstep step waits on someone else; in real time only data counts.
  if (lockstep() && sim_participant_ != 0 &&
      participant_of(heartbeat_rd_, info.publication_handle) == sim_participant_)
    heard_sim(heartbeat_rd_, info);
}

void Navigator::on_clock(const fzm_msg_Clock& c, const dds_sample_info_t& info) {
  heard_sim(clock_rd_, info);
  if (c.dt_s > 0 && std::isfinite(c.dt_s)) dt_s_ = c.dt_s;
  clock_step_ = c.step;
  participants_.clear();
  for (std::uint32_t i = 0; i < c.participants._length; ++i)
    participants_.emplace_back(c.participants._buffer[i]);
  manifest_.clear();
  for (std::uint32_t i = 0; i < c.manifest._length; ++i) {
    const fzm_msg_OutputMark& m = c.manifest._buffer[i];
    auto& seq = manifest_[{m.writer, m.topic, m.key}];
    seq = std::max(seq, m.seq);
  }
  for (auto& [id, r] : robots_)
    if (r.pending) try_step(r);
  if (!c.running && o_.exit_on_clock_end) {
    std::fprintf(stderr, "cyclone-navigator: the clock stopped at step %llu: exiting\n",
                 static_cast<unsigned long long>(c.step));
    exit_requested_ = true;
  }
}

void Navigator::on_state(const fzm_msg_MobileState& s, const dds_sample_info_t& info) {
  heard_sim(state_rd_, info);
  Robot* r = robot(s.robot_id);
  if (!r) return;
  r->state = s;
  if (s.origin.writer[0] != '\0') stamped_inputs_ = true;
  try_step(*r);
}

void Navigator::on_scan(const fzm_msg_RangeScan& s, const dds_sample_info_t& info) {
  heard_sim(scan_rd_, info);
  Robot* r = robot(s.robot_id);
  if (!r) return;
  Scan sc;
  sc.step = s.step;
  sc.stamp_ns = s.stamp_ns;
  sc.angle_min = s.angle_min_rad;
  sc.angle_increment = s.angle_increment_rad;
  sc.ranges.assign(s.ranges_m._buffer, s.ranges_m._buffer + s.ranges_m._length);
  r->scan = std::move(sc);
  try_step(*r);
}

// A step is answered once both its state and its scan are here (either may
// come first) -- and, under the lockstep protocol, its clock and every goal
// its manifest names.
void Navigator::try_step(Robot& r) {
  const auto now = SteadyClock::now();
  r.last_input = now;
  r.silent_stop_sent = false;
  const bool both = r.state && r.scan && r.state->step == r.scan->step;
  if (!both) {
    const std::uint64_t newest = std::max(r.state ? r.state->step : 0, r.scan ? r.scan->step : 0);
    if (!r.answered || newest > *r.answered) {
      if (!r.pending) r.pending_since = now;
      r.pending = true;
    }
    return;
  }
  const std::uint64_t step = r.scan->step;
  if (r.answered && step == *r.answered) {
    // The simulator sent the step again (it re-sends every 0.25 s while it
    // waits): the same answer again, and the ack, without advancing.
    dds_write(command_wr_, &r.last_command);
    dds_write(status_wr_, &r.last_status);
    acknowledge(step);
    return;
  }
  if (r.answered && step < *r.answered) return;
  if (r.state->origin.writer[0] != '\0') {
    // A lockstep simulator: step k waits for Clock{k} and the goals it names.
    const bool clock_in = clock_step_ && *clock_step_ >= step;
    if (!clock_in || (*clock_step_ == step && goals_missing())) {
      if (!r.pending) r.pending_since = now;
      r.pending = true;
      return;
    }
  }
  r.pending = false;
  release_goals();
  const auto platform = platforms_.find(r.id);
  const Decision d =
      drive(*r.state, *r.scan, r.goal, r.arrived,
            platform == platforms_.end() ? Platform{} : platform->second, dt_s_, o_.scan_radius_m);
  publish(r, step, r.scan->stamp_ns, d, true);
  acknowledge(step);
}

// --- outputs

// One DriveCommand, then one NavigationStatus, for `step`.
void Navigator::publish(Robot& r, std::uint64_t step, std::int64_t stamp_ns, const Decision& d,
                        bool remember) {
  if (remember) r.answered = step;
  fzm_msg_DriveCommand cmd{};
  copy_str(cmd.robot_id, r.id);
  cmd.step = step;
  cmd.stamp_ns = stamp_ns;
  cmd.delta_heading_rad = d.delta_heading;
  cmd.delta_speed_mps = d.delta_speed;
  cmd.valid_for_s = o_.valid_for_s;
  dds_write(command_wr_, &cmd);

  fzm_msg_NavigationStatus st{};
  copy_str(st.robot_id, r.id);
  st.step = step;
  st.stamp_ns = stamp_ns;
  st.goal_id = r.goal ? r.goal->id : 0;
  st.state = d.state;
  st.distance_to_goal_m = d.distance_to_goal;
  st.nearest_obstacle_m = d.nearest;
  if (lockstep()) {
    // Stamped: who wrote it, answering which step, its place (1, 2, ...)
    // among this writer's samples on this topic and key.
    copy_str(st.origin.writer, o_.lockstep_name);
    st.origin.step = step;
    st.origin.seq = ++r.status_seq;
  }
  dds_write(status_wr_, &st);
  if (remember) {
    r.last_command = cmd;
    r.last_status = st;
  }
}

Decision Navigator::stop(const Robot& r) const {
  Decision d;
  d.state = fzm_msg_NAV_STOPPED;
  d.delta_speed = r.state && std::isfinite(r.state->speed_mps) ? -r.state->speed_mps : 0.0;
  d.distance_to_goal = r.last_status.distance_to_goal_m;
  return d;
}

// StepAck{step}: once every robot the manifest names (fzm-sim's states of
// step k) that is served here has answered k. `outputs`: the newest seq of
// every (topic, key) this participant has ever written -- its statuses.
void Navigator::acknowledge(std::uint64_t step) {
  if (!lockstep() || clock_step_ != step) return;
  for (const auto& [wtk, seq] : manifest_) {
    const auto& [writer, topic, key] = wtk;
    if (writer != "sim" || topic != kMobileState || !serves(key)) continue;
    const auto it = robots_.find(key);
    if (it == robots_.end() || it->second.answered != step) return;
  }
  std::vector<fzm_msg_OutputMark> marks;
  for (const auto& [id, r] : robots_) {  // (topic, key) order: one topic, keys sorted
    if (r.status_seq == 0) continue;
    fzm_msg_OutputMark m{};
    copy_str(m.writer, o_.lockstep_name);
    copy_str(m.topic, kNavStatus);
    copy_str(m.key, id);
    m.seq = r.status_seq;
    marks.push_back(m);
  }
  fzm_msg_StepAck ack{};
  copy_str(ack.participant, o_.lockstep_name);
  ack.step = step;
  ack.outputs._length = ack.outputs._maximum = static_cast<std::uint32_t>(marks.size());
  ack.outputs._buffer = marks.data();
  ack.outputs._release = false;  // the vector owns the buffer
  dds_write(ack_wr_, &ack);
}

void Navigator::safety(const Robot& r, fzm_msg_SafetyEventKind kind, const std::string& reason,
                       double since_s) {
  fzm_msg_SafetyEvent e{};
  copy_str(e.source, "fzm-navigator");  // the contract's source for navigator reports
  copy_str(e.subject, "robot/" + r.id);
  e.kind = kind;
  e.step = r.state ? r.state->step : 0;
  e.stamp_ns = r.state ? r.state->stamp_ns : 0;
  e.wall_ns = wall_ns();
  e.speed = r.state ? r.state->speed_mps : 0.0;
  e.since_s = since_s;
  copy_str(e.reason, reason);
  dds_write(safety_wr_, &e);
}

void Navigator::heartbeat(fzm_msg_ServiceState state) {
  heartbeat_state_ = state;
  static char version[] = "cyclone-navigator example";
  static char detail[] = "";
  fzm_msg_Heartbeat hb{};
  copy_str(hb.name, o_.name);
  hb.pid = static_cast<std::int32_t>(::getpid());
  hb.version = version;
  hb.state = state;
  hb.seq = ++heartbeat_seq_;
  hb.stamp_ns = wall_ns();
  hb.detail = detail;
  dds_write(heartbeat_wr_, &hb);
}

// The wall-clock checks, every loop: peer loss always; the input deadlines
// only without the lockstep protocol (there simulated time stands still
// while fzm-sim waits, and fzm-sim itself counts a silent controller).
void Navigator::poll(SteadyClock::time_point now) {
  if (peer_last_) {
    const double silent = std::chrono::duration<double>(now - *peer_last_).count();
    if (!peer_lost_ && silent >= o_.peer_timeout_s) {
      peer_lost_ = true;
      char reason[160];
      std::snprintf(reason, sizeof reason, "fzm-sim silent for %.2f s (no clock, state, scan or heartbeat)",
                    silent);
      std::fprintf(stderr, "cyclone-navigator: %s: every robot STOPPED\n", reason);
      for (auto& [id, r] : robots_) {
        if (!r.answered) continue;
        if (!lockstep()) {
          publish(r, *r.answered, r.scan ? r.scan->stamp_ns : 0, stop(r), false);
        } else {
          // Lockstep: the status only, unstamped: nothing that could answer a step.
          fzm_msg_NavigationStatus st = r.last_status;
          st.origin = fzm_msg_LockstepOrigin{};
          st.state = fzm_msg_NAV_STOPPED;
          dds_write(status_wr_, &st);
        }
        safety(r, fzm_msg_SAFETY_PEER_SILENT, reason, silent);
      }
    } else if (peer_lost_ && !peer_gave_up_ && silent >= o_.peer_exit_after_s) {
      peer_gave_up_ = true;
      if (o_.exit_on_clock_end) {
        std::fprintf(stderr, "cyclone-navigator: fzm-sim silent for %.2f s: exiting (status 3)\n", silent);
        exit_code_ = 3;
        exit_requested_ = true;
      }
    }
  }
  if (lockstep() || stamped_inputs_) return;
  const auto deadline = std::chrono::duration<double>(o_.input_deadline_s);
  for (auto& [id, r] : robots_) {
    if (r.pending && now - r.pending_since >= deadline) {
      // Half a step: answer that step with a stop rather than not at all.
      const std::uint64_t step = std::max(r.state ? r.state->step : 0, r.scan ? r.scan->step : 0);
      const std::int64_t stamp =
          r.scan && r.scan->step == step ? r.scan->stamp_ns : (r.state ? r.state->stamp_ns : 0);
      r.pending = false;
      publish(r, step, stamp, stop(r), true);
      std::fprintf(stderr, "cyclone-navigator: %s: step %llu incomplete: stop\n", id.c_str(),
                   static_cast<unsigned long long>(step));
    } else if (r.answered && !r.silent_stop_sent && now - r.last_input >= deadline) {
      // Inputs silent after a complete step: one stop, for the last step.
      r.silent_stop_sent = true;
      publish(r, *r.answered, r.scan ? r.scan->stamp_ns : 0, stop(r), false);
      std::fprintf(stderr, "cyclone-navigator: %s: inputs silent: stop\n", id.c_str());
    }
  }
}

int Navigator::run() {
  // Loopback only: Cyclone reads its configuration from CYCLONEDDS_URI.
  if (!std::getenv("CYCLONEDDS_URI") && !o_.cyclone_config.empty()) {
    const std::string uri = "file://" + o_.cyclone_config;
    setenv("CYCLONEDDS_URI", uri.c_str(), 0);
  }
  // Named, with its pid, as the project's participants are: `fzm status
  // --endpoints` then shows whose endpoints these are.
  dds_qos_t* pq = dds_create_qos();
  dds_qset_entity_name(pq, o_.name.c_str());
  dds_qset_prop(pq, "fzm.pid", std::to_string(::getpid()).c_str());
  participant_ = dds_create_participant(static_cast<dds_domainid_t>(*o_.domain), pq, nullptr);
  dds_delete_qos(pq);
  if (participant_ < 0) {
    std::fprintf(stderr, "cyclone-navigator: cannot create a participant on domain %d: %s\n", *o_.domain,
                 dds_strretcode(participant_));
    return 1;
  }
  // Readers first. The writers come only once the state and scan readers
  // have matched a writer, and inputs are taken only once the command writer
  // has matched a reader: a Fast DDS writer reports "matched" up to ~1 s
  // before Cyclone has learnt it, and a volatile sample written in that
  // window is lost. Delaying our writers makes the other side's "matched"
  // mean that our readers are ready too.
  goal_rd_ = reader(&fzm_msg_LocalGoal_desc, kLocalGoal, kLatched);
  clock_rd_ = reader(&fzm_msg_Clock_desc, "fzm/sim/clock", kLatched);
  state_rd_ = reader(&fzm_msg_MobileState_desc, kMobileState, kStream);
  scan_rd_ = reader(&fzm_msg_RangeScan_desc, "fzm/mobile/scan", kStream);
  heartbeat_rd_ = reader(&fzm_msg_Heartbeat_desc, "fzm/system/heartbeat", kHeartbeat);
  description_rd_ = reader(&fzm_msg_RobotDescription_desc, "fzm/sim/robot_description", kLatched);
  heartbeat_wr_ = writer(&fzm_msg_Heartbeat_desc, "fzm/system/heartbeat", kHeartbeat);
  for (const dds_entity_t e :
       {goal_rd_, clock_rd_, state_rd_, scan_rd_, heartbeat_rd_, description_rd_, heartbeat_wr_})
    if (e < 0) return 1;
  heartbeat(fzm_msg_SERVICE_STARTING);
  std::fprintf(stderr,
               "cyclone-navigator: on domain %d (%s), waiting for fzm/mobile/state and fzm/mobile/scan\n",
               *o_.domain, std::getenv("CYCLONEDDS_URI"));

  const dds_entity_t waitset = dds_create_waitset(participant_);
  for (const dds_entity_t rd : {description_rd_, goal_rd_, clock_rd_, state_rd_, scan_rd_, heartbeat_rd_}) {
    dds_set_status_mask(rd, DDS_DATA_AVAILABLE_STATUS);
    dds_waitset_attach(waitset, rd, rd);
  }
  enum class Phase { kInputs, kOutputs, kRunning } phase = Phase::kInputs;
  auto next_heartbeat = SteadyClock::now();
  while (!g_stop && !exit_requested_) {
    const auto now = SteadyClock::now();
    if (now >= next_heartbeat) {
      heartbeat(heartbeat_state_);  // 2 Hz, whatever the loop does
      next_heartbeat = now + std::chrono::milliseconds(500);
    }
    if (phase == Phase::kInputs) {
      if (matched_publications(state_rd_) > 0 && matched_publications(scan_rd_) > 0) {
        QosSpec command = kCommand;
        command.deadline = static_cast<dds_duration_t>(o_.command_deadline_s * 1e9);
        command_wr_ = writer(&fzm_msg_DriveCommand_desc, "fzm/mobile/drive_cmd", command);
        status_wr_ = writer(&fzm_msg_NavigationStatus_desc, kNavStatus, kStatus);
        ack_wr_ = writer(&fzm_msg_StepAck_desc, "fzm/sim/step_ack", kCommand);
        safety_wr_ = writer(&fzm_msg_SafetyEvent_desc, "fzm/system/safety_event", kEvent);
        if (command_wr_ < 0 || status_wr_ < 0 || ack_wr_ < 0 || safety_wr_ < 0) return 1;
        phase = Phase::kOutputs;
      }
    } else if (phase == Phase::kOutputs && matched_subscriptions(command_wr_) > 0) {
      phase = Phase::kRunning;
      heartbeat(fzm_msg_SERVICE_RUNNING);
      std::fprintf(stderr, "cyclone-navigator: matched: running\n");
    }
    if (phase != Phase::kRunning) {
      dds_sleepfor(DDS_MSECS(20));  // inputs stay in the readers until then
      continue;
    }
    dds_waitset_wait(waitset, nullptr, 0, DDS_MSECS(20));
    // Descriptions and goals before clocks, clocks before states and scans:
    // what a step needs is usually in before the step itself.
    take<fzm_msg_RobotDescription>(description_rd_, [&](const fzm_msg_RobotDescription& d,
                                                        const dds_sample_info_t&) { on_description(d); });
    take<fzm_msg_LocalGoal>(goal_rd_,
                            [&](const fzm_msg_LocalGoal& g, const dds_sample_info_t&) { on_goal(g); });
    take<fzm_msg_Clock>(clock_rd_,
                        [&](const fzm_msg_Clock& c, const dds_sample_info_t& i) { on_clock(c, i); });
    take<fzm_msg_MobileState>(
        state_rd_, [&](const fzm_msg_MobileState& s, const dds_sample_info_t& i) { on_state(s, i); });
    take<fzm_msg_RangeScan>(scan_rd_,
                            [&](const fzm_msg_RangeScan& s, const dds_sample_info_t& i) { on_scan(s, i); });
    take<fzm_msg_Heartbeat>(heartbeat_rd_,
                            [&](const fzm_msg_Heartbeat&, const dds_sample_info_t& i) { on_heartbeat(i); });
    poll(SteadyClock::now());
  }
  heartbeat(fzm_msg_SERVICE_STOPPING);
  return exit_code_;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  const int parsed = parse(argc, argv, options);
  if (parsed != 0) return parsed < 0 ? 0 : parsed;
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  Navigator navigator(options);
  return navigator.run();
}
