# fzm-planner: the two upper levels of the chapter's Fig. 6 (§4.3).
#   map/          fzm_planner_map          the topological map file: sectors, gateways,
#                                          places, frames, polygons (no DDS)
#   topological/  fzm_planner_topological  Dijkstra over the map, plans in the chapter's
#                                          vocabulary, the mission state machine (no DDS)
#   geometric/    fzm_planner_geometric    inside a sector: potential-field sub-goals,
#                                          step execution, blocked gateways (no DDS)
#   levels/       fzm_planner_levels       the levels (--level) and the topics each writes,
#                                          for tools that start fzm-planner (no DDS)
#   dds/          fzm_planner_node         the DDS edge of both levels (--level)
#   cli/          fzm_planner_cli          `fzm plan` and `fzm goal`
#   watch/        fzm-mission-watch        a run's plan and progress, drawn by common/figures
# Arrows: topological -> map; geometric -> topological (it executes a Plan), map.
fzm_library(fzm_planner_map INSTALL
  SOURCES map/src/map.cpp
  INCLUDE_DIRS map/include
  PUBLIC_LIBS fzm_geometry fzm_config
  PRIVATE_LIBS yaml-cpp)

fzm_library(fzm_planner_topological INSTALL
  SOURCES topological/src/csr_graph.cpp topological/src/dijkstra.cpp topological/src/planner.cpp
          topological/src/mission.cpp
  INCLUDE_DIRS topological/include
  PUBLIC_LIBS fzm_planner_map)

fzm_library(fzm_planner_geometric INSTALL
  SOURCES geometric/src/potential_field.cpp geometric/src/execution.cpp geometric/src/params.cpp
  INCLUDE_DIRS geometric/include
  PUBLIC_LIBS fzm_planner_topological fzm_planner_map)

fzm_library(fzm_planner_levels INSTALL
  SOURCES levels/src/levels.cpp
  INCLUDE_DIRS levels/include
  PUBLIC_LIBS fzm_contract)

# `fzm plan` and `fzm goal`, linked into the fzm CLI.
fzm_library(fzm_planner_cli
  SOURCES cli/src/plan_command.cpp cli/src/goal_command.cpp cli/src/cli.cpp
  INCLUDE_DIRS cli/include
  PUBLIC_LIBS fzm_planner_topological fzm_cli_api fzm_dds)

# fzm-planner: the DDS edge (both levels, topics only between them) and its thin main.
fzm_library(fzm_planner_node INSTALL
  SOURCES dds/src/convert.cpp dds/src/node.cpp dds/src/service.cpp
  PUBLIC_LIBS fzm_planner_geometric fzm_planner_topological fzm_app
  PRIVATE_LIBS fzm_planner_levels)
target_include_directories(fzm_planner_node PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/dds/src>)
fzm_executable(fzm-planner SOURCES main.cpp LIBS fzm_planner_node)

# fzm-mission-watch: prints a run's plan and progress, draws its Fig. 10-like figure (common/figures).
fzm_executable(fzm-mission-watch SOURCES watch/watch.cpp
  LIBS fzm_planner_cli fzm_app fzm_figures_msg)
