# bench/: benchmarks that measure a peer side by side in the same run and
# report a ratio. Built with FZM_BUILD_BENCHMARKS; not part of ctest.
foreach(sub common latency fuzzy sim arm navigator planner logger)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
