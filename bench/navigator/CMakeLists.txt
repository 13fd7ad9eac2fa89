# fzm-bench-navigator-step: one navigator step for 16 and 64 beams, beside
# the same step with fuzzylite 6 engines from the same files (same run).
if(TARGET PkgConfig::FUZZYLITE)
  fzm_executable(fzm-bench-navigator-step NOINSTALL SOURCES step_bench.cpp
    LIBS fzm_navigator_core PkgConfig::FUZZYLITE benchmark::benchmark fzm_bench_common)
  target_compile_definitions(fzm-bench-navigator-step PRIVATE FZM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# fzm-bench-navigator-quality: success rate, collisions, time and path ratio
# over seeded cluttered rooms, in-process on the simulator core.
fzm_executable(fzm-bench-navigator-quality NOINSTALL SOURCES quality_bench.cpp
  LIBS fzm_navigator_simloop CLI11::CLI11)
target_compile_definitions(fzm-bench-navigator-quality PRIVATE FZM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Its progress line (fzm/app/progress.hpp) is header-only and DDS-free: the
# include root only, not fzm_app (which brings DDS).
target_include_directories(fzm-bench-navigator-quality PRIVATE ${PROJECT_SOURCE_DIR}/common/app/include)
if(FZM_BUILD_TESTS)
  # Its progress line: on a terminal only; the results the same in a log.
  add_test(NAME bench.navigator_quality_progress
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/quality_progress_test.sh $<TARGET_FILE:fzm-bench-navigator-quality>
            ${CMAKE_CURRENT_BINARY_DIR}/quality_progress_test)
  set_tests_properties(bench.navigator_quality_progress PROPERTIES LABELS "bench;unit" TIMEOUT 120)
endif()

# fzm-bench-navigator-loop: the control loop over DDS against the real
# fzm-navigator process, beside the raw round trip of bench/latency.
if(TARGET fzm_test_harness AND TARGET fzm_latency AND TARGET fzm-navigator)
  fzm_executable(fzm-bench-navigator-loop NOINSTALL SOURCES loop_latency.cpp
    LIBS fzm_latency fzm_test_harness fzm_sim_core CLI11::CLI11)
  add_dependencies(fzm-bench-navigator-loop fzm-navigator fzm-bench-latency)
endif()

# fzm-bench-navigator-track: one navigator step with the tracker of moving
# obstacles (update + nearest threat + step) beside the step alone, same run.
fzm_executable(fzm-bench-navigator-track NOINSTALL SOURCES track_bench.cpp
  LIBS fzm_navigator_core benchmark::benchmark fzm_bench_common)
target_compile_definitions(fzm-bench-navigator-track PRIVATE FZM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# CI smoke run (issue 20): a few hundred round trips of each kind; it fails
# only when one is lost, never on timing.
if(FZM_BUILD_TESTS AND TARGET fzm-bench-navigator-loop)
  add_test(NAME bench.navigator_loop_smoke COMMAND fzm-bench-navigator-loop --count 300 --warmup 30 --smoke)
  set_tests_properties(bench.navigator_loop_smoke PROPERTIES LABELS "bench;integration" TIMEOUT 120)
  # The raw ping-pong on the loop's QoS (--raw-qos loop): its two sides
  # match, and the loop still answers every step beside it.
  add_test(NAME bench.navigator_loop_smoke_loop_qos
    COMMAND fzm-bench-navigator-loop --count 300 --warmup 30 --smoke --raw-qos loop)
  set_tests_properties(bench.navigator_loop_smoke_loop_qos PROPERTIES LABELS "bench;integration" TIMEOUT 120)
endif()
