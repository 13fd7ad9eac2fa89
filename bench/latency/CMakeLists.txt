# The DDS round-trip floor: two processes ping-pong through the project's
# factory. Later control-loop benchmarks run it beside themselves.
fzm_library(fzm_latency SOURCES latency.cpp PUBLIC_LIBS fzm_dds fzm_process)
target_include_directories(fzm_latency PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
fzm_executable(fzm-bench-latency NOINSTALL SOURCES main.cpp LIBS fzm_latency fzm_app)
