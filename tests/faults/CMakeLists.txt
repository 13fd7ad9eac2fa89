# Fault tests (issue 15, label `faults`): processes SIGKILLed mid-run, over
# DDS in real time under `fzm launch`, each test on its own domain, ending
# by itself within its timeout and leaving no process behind.
# planner_* (the planner's levels, docs/planner.md "Restarts"): experiment 3
# with one planner level killed in C2; three tests of about 70 s each.
fzm_gtest(planner_faults_test SOURCES planner_faults_test.cpp
  LIBS fzm_test_harness fzm_dds fzm_sim_core LABELS faults TIMEOUT 400)
add_dependencies(planner_faults_test fzm fzm-planner fzm-sim fzm-navigator)
