# Process-level benchmarks across network namespaces (root; docs/deploy.md,
# "Benchmarks"). Scripts, not in ctest: each is a target that builds what it
# runs and runs it once, printing its table, e.g.
#   cmake --build build --target bench-multihost-rtt
set(_fzm_mh ${CMAKE_CURRENT_SOURCE_DIR})
set(_fzm_bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
add_custom_target(bench-multihost-rtt
  COMMAND ${_fzm_mh}/rtt.sh ${_fzm_bin} ${PROJECT_SOURCE_DIR}
  DEPENDS fzm-bench-latency USES_TERMINAL
  COMMENT "round trip across two namespaces against one (bench/multihost/rtt.sh)")
add_custom_target(bench-multihost-discovery
  COMMAND ${_fzm_mh}/discovery_time.sh ${_fzm_bin} ${PROJECT_SOURCE_DIR}
  DEPENDS fzm-sim fzm-planner fzm-navigator fzm-logger fzm USES_TERMINAL
  COMMENT "discovery time of the office system (bench/multihost/discovery_time.sh)")
add_custom_target(bench-multihost-loss
  COMMAND ${_fzm_mh}/loss_ratio.sh ${_fzm_bin} ${PROJECT_SOURCE_DIR}
  DEPENDS fzm-sim fzm-planner fzm-navigator fzm-logger fzm USES_TERMINAL
  COMMENT "lockstep rate with 5 % loss against without (bench/multihost/loss_ratio.sh)")
