# bench/: benchmarks that measure a peer side by side in the same run and
# report a ratio. Built with FZM_BUILD_BENCHMARKS; not part of ctest.
# (bench/simloop, used by tests too, is added from the top level.)
foreach(sub common latency fuzzy sim arm navigator planner logger multihost fleet)
  add_subdirectory(${sub})
endforeach()
