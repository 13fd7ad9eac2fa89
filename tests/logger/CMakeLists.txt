# Logger tests: unit (core, no DDS), integration (real processes over DDS).
fzm_gtest(fzm_logger_unit_test
  SOURCES cdr_test.cpp store_test.cpp
  LIBS fzm_logger_core fzm_dds
  LABELS unit)

fzm_gtest(fzm_logger_integration_test
  SOURCES record_test.cpp
  LIBS fzm_logger_core fzm_test_harness
  LABELS integration
  TIMEOUT 180)
add_dependencies(fzm_logger_integration_test fzm-logger fzm-logger-pub)
