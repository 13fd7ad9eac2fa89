# fzm: the user's command line. main.cpp only wires each area's subcommands;
# each area's commands live in that area's own fzm_<area>_cli library.
# (Added from the top-level CMakeLists after every area, so all exist.)
add_library(fzm_cli_api INTERFACE)
target_include_directories(fzm_cli_api INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(fzm_cli_api INTERFACE CLI11::CLI11)

fzm_executable(fzm SOURCES main.cpp LIBS
  fzm_cli_api
  fzm_fuzzy_cli
  fzm_dds_cli
  fzm_launch_cli
  fzm_logger_cli
  fzm_planner_cli
  fzm_sim_cli
)
