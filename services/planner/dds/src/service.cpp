#include "service.hpp"

#include <spdlog/spdlog.h>

#include "fzm/app/params_option.hpp"
#include "fzm/planner/levels.hpp"

namespace fzm::planner {

void PlannerService::add_options(CLI::App& app) {
  app.add_option("--map", map_file_, "topological map (YAML, docs/planner.md)")->required();
  app.add_option("--level", level_,
                 "which levels run here: both, topological (plans, mission status) or geometric "
                 "(execution: local goals, step status)")
      ->check(CLI::IsMember(std::vector<std::string>(kLevelNames.begin(), kLevelNames.end())))
      ->capture_default_str();
  lockstep_name_ =
      app.add_option("--lockstep-name", options_.lockstep_name,
                     "its name in the lockstep: what a scenario's `lockstep: {participants}` lists "
                     "and its fzm/sim/step_ack carries (default: planner, or planner/<level> with "
                     "--level topological|geometric, so the two processes of a split differ)");
  app.add_flag("--exit-on-clock-end", exit_on_clock_end_,
               "exit when fzm/sim/clock reports running = false (the end of a simulated run), or when "
               "with status 3 when the simulator, once heard, has sent no clock or state for "
               "sim_exit_after_s (5 s)");
  app.add_option("--door-states", door_states_,
                 "world: the geometric level takes door states from fzm/sim/world; off: it finds a closed "
                 "door only by the navigator getting stuck before it")
      ->check(CLI::IsMember({"world", "off"}))
      ->capture_default_str();
  app.add_option("--tracks", tracks_,
                 "on: the geometric level reads the navigator's tracks (fzm/nav/tracks) and counts a door "
                 "blocked by an obstacle standing in it for obstacle_dwell_s; off: it does not read them")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  app.add_option("--params", params_file_,
                 "parameter file (YAML: config/planner.yaml, docs/planner.md; default: the built-in values "
                 "it lists); the options below override it");
  app::add_list_params_option(app, param_list);
  // Each option below overrides its field of the parameter file when given.
  auto add = [&](const std::string& name, auto field, const std::string& help) {
    CLI::Option* o = app.add_option(name, field(cli_), help)->capture_default_str();
    overrides_.push_back([o, field, this](PlannerParams& p) {
      if (o->count() > 0) field(p) = field(cli_);
    });
  };
  add(
      "--via-tolerance", [](PlannerParams & p) -> auto& { return p.execution.via_tolerance_m; },
      "a via point counts as passed this close (m)");
  add(
      "--goal-tolerance", [](PlannerParams & p) -> auto& { return p.execution.final_tolerance_m; },
      "the mission's goal counts as reached this close (m)");
  add(
      "--max-speed", [](PlannerParams & p) -> auto& { return p.execution.max_speed_mps; },
      "local goals' speed limit inside sectors (m/s)");
  add(
      "--door-speed", [](PlannerParams & p) -> auto& { return p.execution.door_speed_mps; },
      "local goals' speed limit through doors (m/s)");
  add(
      "--blocked-radius", [](PlannerParams & p) -> auto& { return p.execution.blocked_radius_m; },
      "the navigator stuck this close to the next door blocks that door (m)");
  add(
      "--max-retries", [](PlannerParams & p) -> auto& { return p.execution.max_retries; },
      "stuck away from doors: retries per step before it fails");
  add(
      "--obstacle-dwell", [](PlannerParams & p) -> auto& { return p.execution.obstacle_dwell_s; },
      "a tracked obstacle standing in the next door this long blocks it (s, simulated time)");
  add(
      "--max-replans", [](PlannerParams & p) -> auto& { return p.max_replans; },
      "replans per mission before it fails");
}

void PlannerService::configure(app::ServiceContext& context) {
  std::shared_ptr<const TopologicalMap> map;
  try {
    map = std::make_shared<const TopologicalMap>(load_map(map_file_));
  } catch (const MapError& e) {
    throw app::ConfigError(e.what());
  }
  PlannerParams params;
  try {
    if (!params_file_.empty()) params = load_params(params_file_);
  } catch (const ParamError& e) {
    throw app::ConfigError(e.what());
  }
  for (const auto& apply : overrides_) apply(params);
  options_.execution = params.execution;
  options_.max_replans = params.max_replans;
  options_.arrival_tolerance_m = params.arrival_tolerance_m;
  options_.sim_silence_s = params.sim_silence_s;
  options_.sim_exit_after_s = params.sim_exit_after_s;
  if (lockstep_name_->count() == 0 && level_ != "both") options_.lockstep_name = "planner/" + level_;
  const Levels levels = levels_named(level_).value();  // --level is checked against kLevelNames
  options_.topological = levels.topological;
  options_.geometric = levels.geometric;
  options_.door_states = door_states_ == "world";
  options_.tracks = tracks_ == "on";
  try {
    options_.execution.validate();
    node_ = std::make_unique<PlannerNode>(context.participant, map, options_);
  } catch (const std::invalid_argument& e) {
    throw app::ConfigError(std::string("fzm-planner options: ") + e.what());
  }
  spdlog::info(
      "planner: map '{}' ({} sectors, {} gateways, {} places) from {}; levels: {}; door states: {}; "
      "tracks: {}; parameters: {}",
      map->name(), map->sectors().size(), map->gateways().size(), map->places().size(), map_file_, level_,
      door_states_, tracks_, params.source);
}

int PlannerService::run(app::ServiceContext& context) {
  int exit_status = 0;
  while (!context.shutdown.requested()) {
    node_->process(std::chrono::milliseconds(100));
    if (exit_on_clock_end_ && node_->clock_ended()) {
      spdlog::info("planner: the clock stopped: exiting");
      break;
    }
    if (exit_on_clock_end_ && node_->sim_gone()) {
      // Status 3, as fzm-navigator and fzm-arm: the run did not end, its simulator vanished.
      spdlog::warn("planner: the simulator has been silent for {:.1f} s: exiting (status 3)",
                   std::max(options_.sim_exit_after_s, options_.sim_silence_s));
      exit_status = 3;
      break;
    }
  }
  if (const auto errors = node_->counters().errors.load(); errors > 0)
    spdlog::warn("planner: {} input(s) could not be handled (see above)", errors);
  return exit_status;
}

}  // namespace fzm::planner
