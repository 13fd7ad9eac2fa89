# Logger tests: unit (core, no DDS), integration (real processes over DDS).
fzm_gtest(fzm_logger_unit_test
  SOURCES cdr_test.cpp
  LIBS fzm_logger_core fzm_dds
  LABELS unit)
