// The control loop over DDS: this process plays fzm-sim's side (it writes a
// robot's MobileState and RangeScan for step k, as fzm-sim does, on the same
// topics with the same QoS) and times until fzm-navigator's DriveCommand for
// step k arrives (stamped on the thread that receives it). It reports the loop as the issue defines it (the
// scan written -> the command received; the state of the step was written just before, as fzm-sim does) and
// the whole step (from the state's write). Interleaved with it, round trip by round trip, the foundation's
// raw ping-pong (fzm_latency's Pinger, pong side in its own process): on fzm/bench/ping and pong's own QoS,
// or with --raw-qos loop on the loop's QoS endpoint by endpoint (fzm_latency's RawQos::kLoop: the deadlines
// the loop's topics carry, which Fast DDS pays for on every sample). Targets: loop median <= 1.5x and p99 <=
// 2x the raw round trip, on the chapter's navigator (escape off); whole step median <= 1.2x and p99 <= 1.5x
// (issue 20, reported, not asserted), with the navigator's default inputs (auto: best-effort on the built-in
// loopback transport); the same with reliable inputs (--inputs reliable) second and the shipped navigator
// (escape "plan") third, reported without a target.
#include <CLI/CLI.hpp>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <limits>
#include <mutex>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fzm/dds/participant.hpp"
#include "fzm/sim/robots.hpp"
#include "fzm/testing/harness.hpp"
#include "latency.hpp"

namespace {

using namespace std::chrono_literals;
namespace msg = fzm::msg;
namespace topics = fzm::dds::topics;

// The robot this side reports: none (a fixed pose, 0.2 m/s: the navigator's
// work does not depend on where it is), or the simulator's model of one
// kinematics driven by the navigator's commands, as fzm-sim integrates them.
fzm::sim::RobotSpec loop_robot(fzm::sim::Kinematics kinematics) {
  fzm::sim::RobotSpec r;
  r.id = "r1";
  r.start = {1.0, 1.0, 0.0};
  r.max_speed_mps = 0.6;
  r.kinematics = kinematics;
  r.max_accel_mps2 = kinematics == fzm::sim::Kinematics::kOmni ? 1.0 : 0.5;
  r.max_turn_rate_radps = kinematics == fzm::sim::Kinematics::kOmni ? 0.0 : std::numbers::pi / 2;
  r.command_timeout_s = 10.0;  // a lost command here is counted, not braked for
  return r;
}

class LoopSide {
 public:
  LoopSide(fzm::dds::Participant& p, std::optional<fzm::sim::Kinematics> kinematics)
      : goal_(p, topics::kLocalGoal),
        state_(p, topics::kMobileState),
        scan_(p, topics::kRangeScan),
        cmd_(p, topics::kDriveCommand, [this](const msg::DriveCommand& c, const fzm::dds::SampleMeta&) {
          // Stamped on the receiving thread, as the raw ping-pong is.
          const auto t = std::chrono::steady_clock::now();
          {
            std::lock_guard lock(m_);
            last_ = c.step();
            last_at_ = t;
            command_ = {c.step(), c.delta_heading_rad(), c.delta_speed_mps(), c.valid_for_s()};
          }
          cv_.notify_all();
        }) {
    if (kinematics) robot_.emplace(loop_robot(*kinematics));
  }

  bool ready(std::chrono::milliseconds t) {
    return state_.wait_for_matched(1, t) && scan_.wait_for_matched(1, t) && goal_.wait_for_matched(1, t) &&
           cmd_.wait_for_matched(1, t);
  }

  void send_goal() {
    msg::LocalGoal g;
    g.robot_id("r1");
    g.goal_id(1);
    g.position().x_m(100.0);
    g.position().y_m(3.0);
    g.tolerance_m(0.3);
    g.max_speed_mps(0.5);
    g.stop_at_goal(true);
    g.active(true);
    goal_.write(g);
  }

  struct Times {
    double from_state_us = -1;  // the whole step: state written .. command received
    double from_scan_us = -1;   // the loop: scan written .. command received
  };

  // One step as fzm-sim does it: the robot's state, then its scan, then
  // wait for the command. Negative times on timeout.
  Times round_trip(std::uint64_t k) {
    msg::MobileState s;
    s.robot_id("r1");
    s.step(k);
    s.stamp_ns(static_cast<std::int64_t>(k) * 50'000'000);
    s.pose().x_m(1.0);
    s.pose().y_m(1.0);
    s.speed_mps(0.2);
    if (robot_) {
      // The previous step's command, integrated as fzm-sim does before it
      // publishes step k (untimed: the simulator's work, not the loop's).
      std::optional<fzm::sim::DriveInput> cmd;
      {
        std::lock_guard lock(m_);
        cmd = std::exchange(command_, std::nullopt);
      }
      const double now = static_cast<double>(k) * kDt;
      if (cmd) robot_->command(*cmd, now - kDt);
      robot_->integrate(now - kDt, kDt);
      s.pose().x_m(robot_->pose().x);
      s.pose().y_m(robot_->pose().y);
      s.pose().theta_rad(robot_->pose().theta);
      s.speed_mps(robot_->speed());
    }
    msg::RangeScan r;
    r.robot_id("r1");
    r.step(k);
    r.stamp_ns(s.stamp_ns());
    r.angle_min_rad(static_cast<float>(-std::numbers::pi));
    r.angle_increment_rad(static_cast<float>(std::numbers::pi / 8));
    r.range_min_m(0.02f);
    r.range_max_m(5.0f);
    std::vector<float> ranges(16, std::numeric_limits<float>::infinity());
    ranges[(k * 7) % 16] = 1.0f;  // an obstacle somewhere: the controllers do real work
    r.ranges_m(std::move(ranges));
    const auto t0 = std::chrono::steady_clock::now();
    state_.write(s);
    const auto t1 = std::chrono::steady_clock::now();
    scan_.write(r);
    std::unique_lock lock(m_);
    if (!cv_.wait_for(lock, 1s, [&] { return last_ == k; })) return {};
    const auto t2 = last_at_;
    return {std::chrono::duration<double, std::micro>(t2 - t0).count(),
            std::chrono::duration<double, std::micro>(t2 - t1).count()};
  }

 private:
  static constexpr double kDt = 0.05;
  std::optional<fzm::sim::MobileRobot> robot_;
  std::optional<fzm::sim::DriveInput> command_;  // guarded by m_
  fzm::dds::Writer<msg::LocalGoal> goal_;
  fzm::dds::Writer<msg::MobileState> state_;
  fzm::dds::Writer<msg::RangeScan> scan_;
  std::mutex m_;
  std::condition_variable cv_;
  std::uint64_t last_ = std::numeric_limits<std::uint64_t>::max();
  std::chrono::steady_clock::time_point last_at_{};
  fzm::dds::Reader<msg::DriveCommand> cmd_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Control-loop latency (state + scan -> fzm-navigator -> command) beside the raw DDS round trip"};
  std::size_t count = 4000, warmup = 300;
  app.add_option("--count", count, "measured round trips of each kind")->capture_default_str();
  app.add_option("--warmup", warmup, "round trips of each kind before measuring")->capture_default_str();
  std::string raw_qos = "bench";
  app.add_option("--raw-qos", raw_qos,
                 "the raw ping-pong's QoS: bench (fzm/bench/ping and pong as the catalogue has them) or loop "
                 "(the loop's deadlines endpoint by endpoint: bench/latency/latency.hpp)")
      ->check(CLI::IsMember({"bench", "loop"}))
      ->capture_default_str();
  bool smoke = false;
  app.add_flag("--smoke", smoke,
               "exit 0 whatever the ratios, 1 only if a round trip was lost (the CI smoke run; no timing "
               "assertion)");
  CLI11_PARSE(app, argc, argv);
  // The loop with the escape off is the one the targets are on,
  // with the navigator's default inputs: `auto`, best-effort here, on the
  // built-in loopback transport (no repair of a lost input; the simulator on
  // this host). The same loop with state and scan read reliably comes second
  // (--inputs reliable: what a deployment's profile file gets by default).
  // The shipped navigator (escape "plan") runs third: this benchmark's
  // robot never moves, so after 2 s it is "stuck" and the escape drives for
  // the rest of the run, searching its map every 0.5 s of simulated time
  // (one step in ten here) inside the step that asks for it, whose cost
  // shows in the tail; fourth, the same with the searches on the escape's
  // worker thread (escape.plan.background), off the control path.
  // Then the chapter's loop again with the robot moving as each of the
  // simulator's models integrates the commands (issue 18, item 4).
  struct Case {
    const char* label;
    std::vector<std::string> args;
    std::optional<fzm::sim::Kinematics> kinematics;
  };
  const std::vector<Case> cases{
      {"escape off (the other additions on; inputs auto: best-effort on this transport)",
       {"--escape", "off"},
       std::nullopt},
      {"escape off, reliable inputs (--inputs reliable, the default under a profile file)",
       {"--escape", "off", "--inputs", "reliable"},
       std::nullopt},
      {"shipped parameters (escape plan, its searches inside the step)", {}, std::nullopt},
      {"shipped parameters, the escape's searches on its worker thread (--plan-search background)",
       {"--plan-search", "background"},
       std::nullopt},
      {"escape off, the robot moving: omni model", {"--escape", "off"}, fzm::sim::Kinematics::kOmni},
      {"escape off, the robot moving: unicycle model", {"--escape", "off"}, fzm::sim::Kinematics::kUnicycle}};
  try {
    bool met = true;
    for (const Case& c : cases) {
      fzm::testing::DomainLease domain;
      fzm::testing::ProcessGroup procs(domain.id());
      fzm::dds::Participant participant({.domain_id = domain.id(), .name = "fzm-bench-navigator-loop"});
      std::vector<std::string> args{"--log-level", "warn"};
      args.insert(args.end(), c.args.begin(), c.args.end());
      procs.start("navigator", fzm::testing::command_for("fzm-navigator", args));
      procs.start("pong", fzm::testing::command_for("fzm-bench-latency", {"--role", "pong", "--qos", raw_qos,
                                                                          "--log-level", "warn"}));
      LoopSide loop(participant, c.kinematics);
      if (!loop.ready(30s)) throw std::runtime_error("fzm-navigator did not match");
      loop.send_goal();
      std::uint64_t k = 0;
      for (std::size_t i = 0; i < warmup; ++i) loop.round_trip(k++);
      fzm::bench::Pinger pinger(participant, 64, fzm::bench::parse_raw_qos(raw_qos));
      for (std::size_t i = 0; i < warmup; ++i) pinger.round_trip_us();
      // Interleaved, one raw round trip then one loop step, so both see the
      // same load on this shared machine.
      std::vector<double> raw_us, step_us, scan_us;
      std::size_t raw_lost = 0, loop_lost = 0;
      for (std::size_t i = 0; i < count; ++i) {
        const double r = pinger.round_trip_us();
        if (r < 0) {
          ++raw_lost;
        } else {
          raw_us.push_back(r);
        }
        const auto t = loop.round_trip(k++);
        if (t.from_scan_us < 0) {
          ++loop_lost;
        } else {
          step_us.push_back(t.from_state_us);
          scan_us.push_back(t.from_scan_us);
        }
      }
      const auto raw = fzm::bench::summarize(raw_us, raw_lost);
      const auto looped = fzm::bench::summarize(scan_us, loop_lost);
      const auto stepped = fzm::bench::summarize(step_us, loop_lost);
      std::printf("\nfzm-navigator, %s\n\n", c.label);
      std::printf("| round trip (%zu samples) | median us | p90 us | p99 us | max us | lost |\n", count);
      std::printf("|---|---:|---:|---:|---:|---:|\n");
      std::printf("| raw DDS ping-pong, 64 B (fzm_latency, %s) | %.1f | %.1f | %.1f | %.1f | %zu |\n",
                  raw_qos == "loop" ? "the loop's QoS" : "fzm/bench QoS", raw.median_us, raw.p90_us,
                  raw.p99_us, raw.max_us, raw.timeouts);
      std::printf("| control loop: scan -> fzm-navigator -> command | %.1f | %.1f | %.1f | %.1f | %zu |\n",
                  looped.median_us, looped.p90_us, looped.p99_us, looped.max_us, looped.timeouts);
      std::printf(
          "| whole step: state + scan -> fzm-navigator -> command | %.1f | %.1f | %.1f | %.1f | %zu |\n",
          stepped.median_us, stepped.p90_us, stepped.p99_us, stepped.max_us, stepped.timeouts);
      const double rm = looped.median_us / raw.median_us, rp = looped.p99_us / raw.p99_us;
      // Targets: the loop of the chapter's navigator (issue 2, the exit
      // status) and of the shipped escape driving the whole run (issue 20,
      // item 2); the whole step of the chapter's navigator, default (auto:
      // best-effort) and reliable inputs (issue 20, item 3, printed). The rest are
      // reported beside them.
      const auto index = &c - cases.data();
      const bool target = index == 0 || index == 2;
      const bool step_target = index == 0 || index == 1;
      if (smoke) {
        met = met && raw.timeouts == 0 && looped.timeouts == 0;
      } else if (target) {
        met = met && rm <= 1.5 && rp <= 2.0;
      }
      std::printf("\nratio loop (scan -> command) / raw: median %.2fx%s, p99 %.2fx%s\n", rm,
                  target ? (rm <= 1.5 ? " (target <= 1.5x: met)" : " (target <= 1.5x: NOT met)") : "", rp,
                  target ? (rp <= 2.0 ? " (target <= 2x: met)" : " (target <= 2x: NOT met)") : "");
      const double wm = stepped.median_us / raw.median_us, wp = stepped.p99_us / raw.p99_us;
      std::printf("ratio whole step (state + scan -> command) / raw: median %.2fx%s, p99 %.2fx%s\n", wm,
                  step_target ? (wm <= 1.2 ? " (target <= 1.2x: met)" : " (target <= 1.2x: NOT met)") : "",
                  wp,
                  step_target ? (wp <= 1.5 ? " (target <= 1.5x: met)" : " (target <= 1.5x: NOT met)") : "");
    }
    return met ? 0 : (smoke ? 1 : 3);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fzm-bench-navigator-loop: %s\n", e.what());
    return 1;
  }
}
