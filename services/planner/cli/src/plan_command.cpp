#include "fzm/planner/plan_command.hpp"

#include <cmath>
#include <iomanip>
#include <memory>
#include <ostream>

#include "fzm/planner/map.hpp"
#include "fzm/planner/planner.hpp"

namespace fzm::planner {

int run_plan_command(const PlanCommandOptions& options, std::ostream& out, std::ostream& err) {
  std::shared_ptr<const TopologicalMap> map;
  try {
    map = std::make_shared<const TopologicalMap>(load_map(options.map_file));
  } catch (const MapError& e) {
    err << "fzm plan: " << e.what() << '\n';
    return 1;
  }
  const TopologicalPlanner planner(map);
  const auto result = planner.plan(options.from, options.to, options.blocked);
  if (!result) {
    err << "fzm plan: " << result.error().message << '\n';
    return 2;
  }
  const std::vector<PlanStep>& steps = result.value().steps;
  if (options.prose) {
    out << plan_prose(steps, *map) << '\n';
    return 0;
  }
  const std::vector<Verb> verbs = chapter_verbs(steps);
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const PlanStep& step = steps[i];
    out << to_string(verbs[i]) << ' ' << step.object;
    if (options.details) {
      out << std::fixed << std::setprecision(2) << "\tin " << map->sectors()[step.sector].id << " to ("
          << step.target.x << ", " << step.target.y << ", "
          << std::lround(geometry::rad2deg(step.target.theta)) << " deg) cost " << step.cost_m << " m";
      out.unsetf(std::ios::floatfield);
    }
    out << '\n';
  }
  if (options.details) {
    out << std::fixed << std::setprecision(2) << "total " << result.value().total_cost_m << " m\n";
    out.unsetf(std::ios::floatfield);
  }
  return 0;
}

}  // namespace fzm::planner
