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
  PUBLIC_LIBS fzm_config
  PRIVATE_LIBS yaml-cpp)

# `fzm plan` and `fzm goal`, linked into the fzm CLI.
fzm_library(fzm_planner_cli
  SOURCES src/cli/plan_command.cpp src/cli/goal_command.cpp src/cli/cli.cpp
  PUBLIC_LIBS fzm_planner_core fzm_cli_api fzm_dds)

# fzm-planner: the DDS edge (both levels, topics only between them) and its thin main.
fzm_library(fzm_planner_node INSTALL
  SOURCES src/dds/convert.cpp src/dds/node.cpp src/dds/service.cpp
  PUBLIC_LIBS fzm_planner_core fzm_app)
fzm_executable(fzm-planner SOURCES main.cpp LIBS fzm_planner_node)

# fzm-mission-watch: prints a run's plan and progress, draws its Fig. 10-like figure (Cairo).
fzm_executable(fzm-mission-watch SOURCES src/figure/watch.cpp src/figure/figure.cpp
  LIBS fzm_planner_cli fzm_app PkgConfig::CAIRO)
