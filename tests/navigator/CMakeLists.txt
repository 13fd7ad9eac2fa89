# Navigator: core unit tests (no DDS), DDS tests against the real process
# (or a replacement: FZM_NAVIGATOR_BIN), and the §5.2 scenarios with fzm-sim.
fzm_gtest(navigator_core_test SOURCES core_test.cpp params_test.cpp shipped_test.cpp
  LIBS fzm_navigator_core LABELS unit)
