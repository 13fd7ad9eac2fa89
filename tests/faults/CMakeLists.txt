# Fault tests (issue 15, label `faults`): processes SIGKILLed mid-run, over
# DDS in real time under `fzm launch`, each test on its own domain, ending
# by itself within its timeout and leaving no process behind. Files:
# stop_* (the safe stop and peer loss: docs/sim.md "Safe stop",
# docs/navigator.md and docs/arm.md "Peer loss"), planner_* (the planner's
# levels, docs/planner.md "Restarts": experiment 3 with one planner level
# killed in C2, at twice the wall clock; three tests of about 35 s each). The logger's is
# tests/logger/fault_test.cpp. The unit tests of the same logic (no DDS)
# carry label unit.
fzm_gtest(stop_peer_watch_test SOURCES stop_peer_watch_test.cpp LIBS fzm_app LABELS unit)

# Three services and a launcher in real time; beside another test they would
# still pass (the assertions are physics with margins), only with less slack.
fzm_gtest(stop_fault_test SOURCES stop_test.cpp LIBS fzm_test_harness fzm_dds fzm_process
  LABELS faults TIMEOUT 180 RUN_SERIAL)
add_dependencies(stop_fault_test fzm fzm-sim fzm-navigator fzm-arm fzm-test-controller)

fzm_gtest(planner_faults_test SOURCES planner_faults_test.cpp
  LIBS fzm_test_harness fzm_dds fzm_sim_core LABELS faults TIMEOUT 400 RUN_SERIAL)
add_dependencies(planner_faults_test fzm fzm-planner fzm-sim fzm-navigator)
