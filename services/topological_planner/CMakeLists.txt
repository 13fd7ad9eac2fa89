# fzm-planner: the topological level (map, Dijkstra, plans) and, later, the
# geometric level. fzm_planner_core holds the logic and includes no DDS.
fzm_library(fzm_planner_core INSTALL
  SOURCES
    src/core/csr_graph.cpp
    src/core/dijkstra.cpp
    src/core/execution.cpp
    src/core/map.cpp
    src/core/mission.cpp
    src/core/planner.cpp
    src/core/polygon.cpp
    src/core/potential_field.cpp
  PRIVATE_LIBS yaml-cpp)

# `fzm plan`, linked into the fzm CLI.
fzm_library(fzm_planner_cli
  SOURCES src/cli/plan_command.cpp src/cli/cli.cpp
  PUBLIC_LIBS fzm_planner_core fzm_cli_api)
