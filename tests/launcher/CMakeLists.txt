# The launcher: parser and supervisor policy without processes (unit), and
# the real `fzm launch` / `fzm status` supervising real processes (integration).
fzm_gtest(fzm_launcher_unit_test SOURCES deployment_test.cpp supervisor_test.cpp
  LIBS fzm_launcher LABELS unit)

fzm_executable(fzm-test-launchee NOINSTALL SOURCES launchee.cpp LIBS CLI11::CLI11)

fzm_gtest(fzm_launcher_integration_test SOURCES launch_test.cpp runtime_test.cpp
  LIBS fzm_test_harness fzm_process fzm_launcher LABELS integration TIMEOUT 90)
add_dependencies(fzm_launcher_integration_test fzm fzm-test-launchee fzm-test-peer fzm-navigator)
# The shipped deploy/latency.yaml runs the latency benchmark's two sides.
if(FZM_BUILD_BENCHMARKS)
  add_dependencies(fzm_launcher_integration_test fzm-bench-latency)
  target_compile_definitions(fzm_launcher_integration_test PRIVATE FZM_HAVE_LATENCY_BENCH=1)
endif()
