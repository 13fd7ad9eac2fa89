# Planning time: our CSR Dijkstra beside Boost.Graph's, same graphs, same run.
if(NOT TARGET Boost::graph)
  message(WARNING "Boost.Graph not found: fzm-bench-planner (needs it as the peer) is not built")
  return()
endif()
fzm_executable(fzm-bench-planner NOINSTALL SOURCES planner_bench.cpp
  LIBS fzm_planner_topological Boost::graph benchmark::benchmark)
target_include_directories(fzm-bench-planner PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
