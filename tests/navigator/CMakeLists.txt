# Navigator: core unit tests (no DDS), DDS tests against the real process
# (or a replacement: FZM_NAVIGATOR_BIN), and the §5.2 scenarios with fzm-sim.
fzm_gtest(navigator_core_test SOURCES core_test.cpp params_test.cpp shipped_test.cpp chapter_test.cpp map_test.cpp platform_test.cpp
  tracker_test.cpp tracking_test.cpp guard_test.cpp
  LIBS fzm_navigator_core LABELS unit)

# The quality benchmark's worlds and collision classes (in-process, no DDS).
# TIMEOUT: the dense halls' reference paths take 43 s in the sanitizer build
# alone, and ran past the default 60 s beside other tests there.
fzm_gtest(navigator_bench_worlds_test SOURCES collision_class_test.cpp
  LIBS fzm_navigator_simloop LABELS unit TIMEOUT 180)

fzm_gtest(navigator_dds_test SOURCES dds_test.cpp
  LIBS fzm_test_harness fzm_conform LABELS integration TIMEOUT 90)
add_dependencies(navigator_dds_test fzm-navigator)
# The same contract clauses against fzm-navigator --inputs reliable (its
# default here, on the built-in loopback transport, is best-effort:
# docs/navigator.md; with a profile file, reliable).
add_test(NAME NavigatorContract.ReliableInputs
  COMMAND navigator_dds_test --gtest_filter=Clauses/*)
set_tests_properties(NavigatorContract.ReliableInputs PROPERTIES
  LABELS integration TIMEOUT 120 RUN_SERIAL TRUE
  ENVIRONMENT "FZM_NAVIGATOR_BIN=$<TARGET_FILE:fzm-navigator> --inputs reliable")

# §5.2 scenarios and the U trap: fzm-sim + fzm-navigator in lockstep.
fzm_gtest(navigator_scenario_test SOURCES scenario_test.cpp
  LIBS fzm_test_harness fzm_dds fzm_navigator_simloop LABELS system TIMEOUT 420)
add_dependencies(navigator_scenario_test fzm-navigator fzm-sim)

# Moving obstacles (issue 19, item 4): a head-on pedestrian, a crossing cart,
# a walker standing in the door; scenarios/movers/, lockstep over DDS.
fzm_gtest(navigator_movers_dds_test SOURCES movers_dds_test.cpp
  LIBS fzm_test_harness fzm_dds fzm_navigator_simloop LABELS system TIMEOUT 300)
add_dependencies(navigator_movers_dds_test fzm-navigator fzm-sim)
