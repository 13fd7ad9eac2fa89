# fzm-arm tests. core: no DDS (unit). The shipped controllers and the
# DDS/system tests are added as their inputs exist.
fzm_gtest(arm_core_test SOURCES core_test.cpp LIBS fzm_arm_core LABELS unit)
