# fzm-bench-logger: process-level recording throughput vs raw SQLite inserts.
fzm_executable(fzm-bench-logger NOINSTALL SOURCES bench_logger.cpp LIBS fzm_logger_core fzm_process fzm_dds CLI11::CLI11)
# The floor it is measured against: a reader that only counts (same topic, QoS, type support).
fzm_executable(fzm-bench-logger-bare-reader NOINSTALL SOURCES bare_reader.cpp LIBS fzm_logger_dds)
add_dependencies(fzm-bench-logger fzm-logger fzm-logger-pub fzm-bench-logger-bare-reader)

# CI smoke run (issue 20): a few thousand samples through the bare reader and
# the logger; it fails when a sample is missing or lost, never on timing.
if(FZM_BUILD_TESTS)
  add_test(NAME bench.logger_smoke
    COMMAND fzm-bench-logger --samples 4000 --publishers 2 --sizes 64 --dir ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(bench.logger_smoke PROPERTIES LABELS "bench;integration" TIMEOUT 180)
endif()
