# The test harness: free domain ids, real processes that are always reaped,
# waiting with deadlines. Used by every DDS integration and system test.
fzm_library(fzm_test_harness
  SOURCES src/process_group.cpp
  PUBLIC_LIBS fzm_process fzm_dds)
target_compile_definitions(fzm_test_harness PRIVATE FZM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
