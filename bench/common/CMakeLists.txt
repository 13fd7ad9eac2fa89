# fzm_bench_common: what the Google Benchmark programs share (header only).
if(TARGET benchmark::benchmark)
  add_library(fzm_bench_common INTERFACE)
  target_include_directories(fzm_bench_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(fzm_bench_common INTERFACE benchmark::benchmark)
endif()
