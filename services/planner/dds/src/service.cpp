#include "service.hpp"

#include <spdlog/spdlog.h>

namespace fzm::planner {

void PlannerService::add_options(CLI::App& app) {
  app.add_option("--map", map_file_, "topological map (YAML, docs/planner.md)")->required();
  app.add_option("--level", level_,
                 "which levels run here: both, topological (plans, mission status) or geometric "
                 "(execution: local goals, step status)")
      ->check(CLI::IsMember({"both", "topological", "geometric"}))
      ->capture_default_str();
  app.add_option("--door-states", door_states_,
                 "world: the geometric level takes door states from fzm/sim/world; off: it finds a closed "
                 "door only by the navigator getting stuck before it")
      ->check(CLI::IsMember({"world", "off"}))
      ->capture_default_str();
  auto& e = options_.execution;
  app.add_option("--via-tolerance", e.via_tolerance_m, "a via point counts as passed this close (m)")
      ->capture_default_str();
  app.add_option("--goal-tolerance", e.final_tolerance_m,
                 "the mission's goal counts as reached this close (m)")
      ->capture_default_str();
  app.add_option("--max-speed", e.max_speed_mps, "local goals' speed limit inside sectors (m/s)")
      ->capture_default_str();
  app.add_option("--door-speed", e.door_speed_mps, "local goals' speed limit through doors (m/s)")
      ->capture_default_str();
  app.add_option("--blocked-radius", e.blocked_radius_m,
                 "the navigator stuck this close to the next door blocks that door (m)")
      ->capture_default_str();
  app.add_option("--max-retries", e.max_retries, "stuck away from doors: retries per step before it fails")
      ->capture_default_str();
  app.add_option("--max-replans", options_.max_replans, "replans per mission before it fails")
      ->capture_default_str();
}

void PlannerService::configure(app::ServiceContext& context) {
  std::shared_ptr<const TopologicalMap> map;
  try {
    map = std::make_shared<const TopologicalMap>(load_map(map_file_));
  } catch (const MapError& e) {
    throw app::ConfigError(e.what());
  }
  options_.topological = level_ != "geometric";
  options_.geometric = level_ != "topological";
  options_.door_states = door_states_ == "world";
  try {
    options_.execution.validate();
    node_ = std::make_unique<PlannerNode>(context.participant, map, options_);
  } catch (const std::invalid_argument& e) {
    throw app::ConfigError(std::string("fzm-planner options: ") + e.what());
  }
  spdlog::info("planner: map '{}' ({} sectors, {} gateways, {} places) from {}; levels: {}; door states: {}",
               map->name(), map->sectors().size(), map->gateways().size(), map->places().size(), map_file_,
               level_, door_states_);
}

int PlannerService::run(app::ServiceContext& context) {
  while (!context.shutdown.requested()) node_->process(std::chrono::milliseconds(100));
  if (const auto errors = node_->counters().errors.load(); errors > 0)
    spdlog::warn("planner: {} input(s) could not be handled (see above)", errors);
  return 0;
}

}  // namespace fzm::planner
