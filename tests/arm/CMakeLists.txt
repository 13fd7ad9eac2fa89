# fzm-arm tests. core: no DDS (unit). The shipped controllers and the
# DDS/system tests are added as their inputs exist.
fzm_gtest(arm_core_test SOURCES core_test.cpp LIBS fzm_arm_core LABELS unit)

fzm_gtest(arm_figure_test SOURCES figure_test.cpp LIBS fzm_figures_msg LABELS unit)

# fzm-arm over DDS against its contract: one test per clause of the
# conformance kit (`fzm conform arm`); FZM_ARM_BIN may name a replacement.
fzm_gtest(arm_node_test SOURCES node_test.cpp LIBS fzm_test_harness fzm_conform LABELS integration TIMEOUT 90)
add_dependencies(arm_node_test fzm-arm)

# The controller closed around the simulator's core, in one process (no DDS).
fzm_executable(fzm-arm-loop NOINSTALL SOURCES closed_loop_tool.cpp LIBS fzm_arm_core fzm_sim_core)
fzm_gtest(arm_closed_loop_test SOURCES closed_loop_test.cpp LIBS fzm_arm_core fzm_sim_core LABELS unit)

# Chapter 5.1 over DDS in lockstep: fzm-sim + fzm-arm + the recording test.
fzm_gtest(arm_scenario_test SOURCES scenario_test.cpp
  LIBS fzm_test_harness fzm_arm_recorder fzm_sim_core yaml-cpp LABELS system TIMEOUT 300)
add_dependencies(arm_scenario_test fzm-arm fzm-sim)
