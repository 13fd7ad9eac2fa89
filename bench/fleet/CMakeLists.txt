# fzm-bench-fleet (issue 20, item 4): N robots with their navigators in
# lockstep over DDS, one fzm-navigator per robot beside one for all.
# The scenario it writes and its figures (fleet.hpp), without processes.
fzm_library(fzm_bench_fleet SOURCES fleet.cpp PUBLIC_LIBS fzm_config)
target_include_directories(fzm_bench_fleet PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
fzm_executable(fzm-bench-fleet NOINSTALL SOURCES main.cpp
  LIBS fzm_bench_fleet fzm_sim_core fzm_process fzm_dds CLI11::CLI11)
add_dependencies(fzm-bench-fleet fzm-sim fzm-navigator)

# CI smoke run: 1 and 4 robots, both deployments, 50 steps (250 robot-steps
# each way); it fails when a run does not reach its steps or a row is
# missing, never on timing (smoke.cmake).
if(FZM_BUILD_TESTS)
  # The scenario it writes and the figures' arithmetic, without processes.
  fzm_gtest(fzm_bench_fleet_test SOURCES fleet_test.cpp LIBS fzm_bench_fleet fzm_sim_core LABELS unit)
  add_test(NAME bench.fleet_smoke
    COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:fzm-bench-fleet> -DSTEPS=50 -DROBOTS=1,4
            -P ${CMAKE_CURRENT_SOURCE_DIR}/smoke.cmake)
  set_tests_properties(bench.fleet_smoke PROPERTIES LABELS "bench;integration" TIMEOUT 300)
endif()
