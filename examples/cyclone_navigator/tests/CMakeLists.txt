# The Cyclone DDS navigator in CI (label integration; each test leases its
# own DDS domain: fzm run and the contract tests' harness do).

# (a) fzm run of a Robuter scenario with it in place of fzm-navigator;
# its peer-loss report against a real fzm-sim.
fzm_gtest(cyclone_navigator_run_test SOURCES run_test.cpp
  LIBS fzm_process fzm_sim_core fzm_test_harness fzm_dds LABELS integration TIMEOUT 60)
add_dependencies(cyclone_navigator_run_test cyclone-navigator fzm fzm-sim)

# (b) The conformance kit against it, as a user runs it (docs/conformance.md):
# every clause of the navigator's contract must pass...
add_test(NAME cyclone_navigator.conform
  COMMAND fzm conform navigator -- $<TARGET_FILE:cyclone-navigator>)
set_tests_properties(cyclone_navigator.conform PROPERTIES LABELS integration TIMEOUT 120)
# ...and a deliberately broken variant (a 100 s input deadline where the
# contract says 0.5 s) must fail, naming the clause it breaks.
add_test(NAME cyclone_navigator.conform_broken_variant_fails
  COMMAND fzm conform navigator --only silence.half-step-stop -- $<TARGET_FILE:cyclone-navigator> --input-deadline 100)
set_tests_properties(cyclone_navigator.conform_broken_variant_fails PROPERTIES
  LABELS integration TIMEOUT 60
  PASS_REGULAR_EXPRESSION "FAIL  silence.half-step-stop"
  FAIL_REGULAR_EXPRESSION "pass  silence.half-step-stop")

# ...and one that offers a 5 s deadline on drive_cmd where the contract's
# readers ask for 2 s: it never matches, and the kit says why, from the
# discovery data, within seconds rather than the 30 s match timeout.
add_test(NAME cyclone_navigator.conform_wrong_qos_named
  COMMAND fzm conform navigator --only heartbeat -- $<TARGET_FILE:cyclone-navigator> --command-deadline 5)
set_tests_properties(cyclone_navigator.conform_wrong_qos_named PROPERTIES
  LABELS integration TIMEOUT 60
  PASS_REGULAR_EXPRESSION "FAIL  heartbeat.*deadline: requested 2 s, offered 5 s"
  FAIL_REGULAR_EXPRESSION "pass  heartbeat")

# (c) Nothing leaves loopback: the fzm run of (a) under the capture of every
# other interface (tests/dds/no_leak_test.sh; root only, else skipped).
add_test(NAME cyclone_navigator.no_traffic_off_loopback
  COMMAND ${PROJECT_SOURCE_DIR}/tests/dds/no_leak_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
          $<TARGET_FILE:cyclone_navigator_run_test>)
set_tests_properties(cyclone_navigator.no_traffic_off_loopback PROPERTIES
  LABELS integration TIMEOUT 120 SKIP_RETURN_CODE 77 RESOURCE_LOCK network_capture)
