# Planner libraries (map, topological, geometric) and `fzm plan`: unit tests, no DDS.
fzm_gtest(planner_map_test SOURCES map_test.cpp potential_field_test.cpp params_test.cpp LIBS fzm_planner_geometric LABELS unit)
fzm_gtest(planner_plan_test SOURCES plan_test.cpp LIBS fzm_planner_topological LABELS unit)
fzm_gtest(planner_levels_test SOURCES levels_test.cpp LIBS fzm_planner_levels LABELS unit)
fzm_gtest(planner_cli_test SOURCES cli_test.cpp LIBS fzm_planner_cli LABELS unit)
if(TARGET Boost::graph)
  # Boost.Graph is the oracle here only; the product never links it.
  fzm_gtest(planner_dijkstra_test SOURCES dijkstra_test.cpp LIBS fzm_planner_topological Boost::graph LABELS unit)
else()
  message(WARNING "Boost.Graph not found: planner_dijkstra_test (Dijkstra vs Boost oracle) is not built")
endif()
fzm_gtest(planner_execution_test SOURCES execution_test.cpp LIBS fzm_planner_geometric fzm_planner_topological LABELS unit)
fzm_gtest(planner_goal_test SOURCES goal_test.cpp LIBS fzm_planner_cli fzm_test_harness LABELS unit)
# The DDS edge's conversions (the obstacle mark in StepStatus.reason, the tracks).
fzm_gtest(planner_convert_test SOURCES convert_test.cpp LIBS fzm_planner_node LABELS unit)
# fzm-planner as a process against a fake simulator + navigator (FZM_PLANNER_BIN for a replacement).
fzm_gtest(planner_dds_test SOURCES dds_test.cpp LIBS fzm_test_harness fzm_conform LABELS integration TIMEOUT 300)
add_dependencies(planner_dds_test fzm-planner fzm)
# The §5.3 experiments, the D7 replan and two robots, end to end in lockstep.
fzm_gtest(planner_system_test SOURCES system_test.cpp
  LIBS fzm_test_harness fzm_dds fzm_sim_core fzm_planner_topological LABELS system TIMEOUT 300)
add_dependencies(planner_system_test fzm-planner fzm-sim fzm-navigator)
