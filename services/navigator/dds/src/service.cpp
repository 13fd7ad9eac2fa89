#include <spdlog/spdlog.h>

#include <algorithm>

#include "fzm/app/params_option.hpp"
#include "fzm/app/peer_options.hpp"
#include "node.hpp"

#ifndef FZM_NAVIGATOR_DEFAULT_PARAMS
#define FZM_NAVIGATOR_DEFAULT_PARAMS "config/navigator.yaml"
#endif

namespace fzm::navigator {

void NavigatorService::add_options(CLI::App& app) {
  params_file_ = FZM_NAVIGATOR_DEFAULT_PARAMS;
  app.add_option("--params", params_file_, "navigator parameter file (YAML, docs/navigator.md)")
      ->capture_default_str();
  app::add_list_params_option(app, param_list);
  app.add_option("--speed-mode", speed_mode_,
                 "override the file's speed_mode: steering_velocity (both controllers) or steering_only "
                 "(constant speed)")
      ->check(CLI::IsMember({"steering_velocity", "steering_only"}));
  app.add_option("--escape", escape_, kEscapeOptionHelp);
  app.add_option("--plan-search", plan_search_,
                 "override escape.plan.background: the plan escape's searches on a worker thread "
                 "(background) or inside the step that asks for them (in-step, the shipped files' choice)")
      ->check(CLI::IsMember({"background", "in-step"}));
  app.add_option("--input-deadline", input_deadline_s_,
                 "override input_deadline_s: wall-clock seconds without a step's state + scan before "
                 "commanding a stop (longer for a slowed-down replay)")
      ->check(CLI::PositiveNumber);
  app.add_option("--robot", robots_, "serve only this robot id (repeatable; default: every robot seen)");
  app.add_option("--lockstep-name", lockstep_name_,
                 "its name in the lockstep: what a scenario's `lockstep: {participants}` lists and its "
                 "fzm/sim/step_ack carries")
      ->capture_default_str();
  app.add_option("--inputs", inputs_,
                 "how state and scan are read: reliable, best-effort (the step nearer one round trip, a "
                 "lost input not repaired), or auto: best-effort on the built-in loopback transport (the "
                 "simulator on this host), reliable with --profile (docs/navigator.md)")
      ->check(CLI::IsMember({"auto", "reliable", "best-effort"}))
      ->capture_default_str();
  app::add_peer_options(app, peer_, "clock, state, scan, heartbeat", "every robot is reported NAV_STOPPED");
}

void NavigatorService::configure(app::ServiceContext& context) {
  NavigatorParams params;
  bool best_effort = false;  // what --inputs resolved to, for the log
  try {
    params = load_params(params_file_);
    if (!speed_mode_.empty()) params.speed_mode = *parse_speed_mode(speed_mode_);
    if (!escape_.empty()) apply_escape_option(params, escape_);
    if (!plan_search_.empty()) params.escape.plan.background = plan_search_ == "background";
    if (input_deadline_s_ > 0) params.input_deadline_s = input_deadline_s_;
    const ControllerSet controllers = load_controllers(params);
    // Build one navigator now so unknown behaviour ids fail at start-up.
    Navigator probe(params, controllers);
    NodeOptions options;
    options.robots.insert(robots_.begin(), robots_.end());
    options.exit_on_clock_end = peer_.exit_on_clock_end;
    options.lockstep_name = lockstep_name_;
    options.peer_timeout_s = peer_.timeout_s;
    options.peer_exit_after_s = peer_.exit_after_or_timeout_s();
    options.best_effort_inputs = best_effort =
        inputs_best_effort(inputs_, context.participant.loopback_only());
    node_ = std::make_unique<NavigatorNode>(context.participant, params, controllers, std::move(options),
                                            &context.shutdown);
  } catch (const ParamError& e) {
    throw app::ConfigError(e.what());
  }
  spdlog::info("navigator: {} ({}, escape {}), scan radius {:.2f} m, inputs {}{}", params.source,
               to_string(params.speed_mode), params.escape.enabled ? params.escape.behavior : "off",
               params.scan_radius_m, best_effort ? "best-effort" : "reliable",
               inputs_ == "auto" ? " (auto)" : "");
}

int NavigatorService::run(app::ServiceContext& context) {
  using namespace std::chrono_literals;
  // The deadline checks need a resolution well below input_deadline_s.
  while (!context.shutdown.wait_for(20ms)) node_->poll(NavigatorNode::Clock::now());
  const auto& c = node_->counters();
  spdlog::info(
      "navigator: {} steps, {} late stops, {} silence stops, fzm-sim lost {} time(s), {} write failures, {} "
      "callback errors",
      c.steps.load(), c.late_stops.load(), c.silence_stops.load(), c.peer_lost.load(),
      c.write_failures.load(), c.callback_errors.load());
  return node_->exit_code();
}

void NavigatorService::cleanup() {
  node_.reset();
}

}  // namespace fzm::navigator
