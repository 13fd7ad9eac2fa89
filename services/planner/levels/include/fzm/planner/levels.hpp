#pragma once
/// @file
/// fzm-planner's levels and what each writes: the planner's own description,
/// for the tools that start it and must know its writers before it runs
/// (`fzm run --record` makes the logger await them, services/cli/run). No DDS:
/// the topics are the contract's (common/contract), and a test keeps these
/// lists equal to the catalogue's publishers column ("fzm-planner
/// (topological level)", "fzm-planner (geometric level)").

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fzm/contract/topics.hpp"

namespace fzm::planner {

/// The levels one fzm-planner process runs: both by default; `--level
/// topological` or `--level geometric` splits them into two processes that
/// talk only through the topics below (docs/architecture.md).
struct Levels {
  bool topological = true;
  bool geometric = true;
  friend bool operator==(const Levels&, const Levels&) = default;
};

/// The values of fzm-planner's `--level`, as its help lists them.
inline constexpr std::array<std::string_view, 3> kLevelNames{"both", "topological", "geometric"};

/// The levels `--level <name>` runs; nullopt for a name not in kLevelNames.
std::optional<Levels> levels_named(std::string_view name);

/// The levels fzm-planner runs when started with `args` (its arguments,
/// without the program): those of its `--level L` or `--level=L` (the last
/// one given), both when there is none; neither for a name it does not know
/// (it then refuses to start).
Levels levels_in(const std::vector<std::string>& args);

namespace writes {
namespace t = contract::topics;
/// The topological level: plans, mission status, the map it plans on.
inline constexpr std::array<const contract::TopicSpec*, 3> kTopological{&t::kPlan, &t::kMissionStatus,
                                                                        &t::kTopologicalMap};
/// The geometric level: local goals, step status.
inline constexpr std::array<const contract::TopicSpec*, 2> kGeometric{&t::kLocalGoal, &t::kStepStatus};
/// The process whatever its levels: its lockstep acknowledgements and heartbeats.
inline constexpr std::array<const contract::TopicSpec*, 2> kProcess{&t::kStepAck, &t::kHeartbeat};
}  // namespace writes

/// The topics a process running `levels` writes, in catalogue order
/// (contract::topics::kAll).
std::vector<std::string_view> topics_written(Levels levels);

}  // namespace fzm::planner
