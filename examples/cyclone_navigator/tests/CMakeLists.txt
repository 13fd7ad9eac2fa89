# The Cyclone DDS navigator in CI (label integration; each test leases its
# own DDS domain: fzm run and the contract tests' harness do).

# (a) fzm run of a Robuter scenario with it in place of fzm-navigator.
fzm_gtest(cyclone_navigator_run_test SOURCES run_test.cpp
  LIBS fzm_process fzm_sim_core LABELS integration TIMEOUT 60)
add_dependencies(cyclone_navigator_run_test cyclone-navigator fzm fzm-sim)
