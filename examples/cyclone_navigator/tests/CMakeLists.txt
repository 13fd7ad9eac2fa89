# The Cyclone DDS navigator in CI (label integration; each test leases its
# own DDS domain: fzm run and the contract tests' harness do).

# (a) fzm run of a Robuter scenario with it in place of fzm-navigator;
# its peer-loss report against a real fzm-sim.
fzm_gtest(cyclone_navigator_run_test SOURCES run_test.cpp
  LIBS fzm_process fzm_sim_core fzm_test_harness fzm_dds LABELS integration TIMEOUT 60)
add_dependencies(cyclone_navigator_run_test cyclone-navigator fzm fzm-sim)

# (b) The project's navigator contract tests (tests/navigator/dds_test.cpp)
# against it, through FZM_NAVIGATOR_BIN as for any replacement: every
# NavigatorDds.* and NavigatorDdsLockstep.* test (all pass; README.md).
if(TARGET navigator_dds_test)
  add_test(NAME cyclone_navigator.contract
    COMMAND navigator_dds_test --gtest_filter=NavigatorDds.*:NavigatorDdsLockstep.*)
  set_tests_properties(cyclone_navigator.contract PROPERTIES
    LABELS integration TIMEOUT 90
    ENVIRONMENT "FZM_NAVIGATOR_BIN=$<TARGET_FILE:cyclone-navigator>")
  add_dependencies(navigator_dds_test cyclone-navigator)
endif()

# (c) Nothing leaves loopback: the fzm run of (a) under the capture of every
# other interface (tests/dds/no_leak_test.sh; root only, else skipped).
add_test(NAME cyclone_navigator.no_traffic_off_loopback
  COMMAND ${PROJECT_SOURCE_DIR}/tests/dds/no_leak_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
          $<TARGET_FILE:cyclone_navigator_run_test>)
set_tests_properties(cyclone_navigator.no_traffic_off_loopback PROPERTIES
  LABELS integration TIMEOUT 120 SKIP_RETURN_CODE 77 RESOURCE_LOCK network_capture)
