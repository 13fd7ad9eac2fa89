# Fault tests (issue 15): real time, over DDS, under `fzm launch` with restart
# policies; processes killed with SIGKILL mid-mission. Label `faults`.
# The planner's levels (helper H-mission): tests/faults/planner_*.
fzm_gtest(planner_faults_test SOURCES planner_faults_test.cpp
  LIBS fzm_test_harness fzm_dds fzm_sim_core LABELS faults TIMEOUT 400)
add_dependencies(planner_faults_test fzm fzm-planner fzm-sim fzm-navigator)
