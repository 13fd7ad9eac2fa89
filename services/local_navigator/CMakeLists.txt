# fzm-navigator: the mobile local navigator (chapter §4.1-4.2).
#   fzm_navigator_core  no DDS: scan reduction, the two fuzzy controllers,
#                       behaviours (fuzzy seek, wall-following escape), stuck
#                       detection, parameters
#   fzm_navigator_node  the DDS edge: keyed topics in, commands and status out
fzm_library(fzm_navigator_core INSTALL
  SOURCES src/core/scan.cpp src/core/params.cpp src/core/controllers.cpp src/core/behavior.cpp
          src/core/navigator.cpp src/core/occupancy_memory.cpp src/core/grid_planner.cpp
          src/core/planned_escape.cpp
  PUBLIC_LIBS fzm_fuzzy fzm_config
  PRIVATE_LIBS yaml-cpp)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/dds/node.cpp)
  fzm_library(fzm_navigator_node INSTALL
    SOURCES src/dds/node.cpp src/dds/service.cpp
    PUBLIC_LIBS fzm_navigator_core fzm_app)
  target_compile_definitions(fzm_navigator_node PRIVATE
    FZM_NAVIGATOR_DEFAULT_PARAMS="${PROJECT_SOURCE_DIR}/config/navigator.yaml")
  fzm_executable(fzm-navigator SOURCES main.cpp LIBS fzm_navigator_node)
endif()

# The navigator driving the simulator core in-process (no DDS): for the
# navigation-quality benchmark and figures.
if(TARGET fzm_sim_core)
  add_library(fzm_navigator_simloop simloop/src/simloop.cpp simloop/src/clutter.cpp simloop/src/figure.cpp)
  fzm_target_defaults(fzm_navigator_simloop)
  target_include_directories(fzm_navigator_simloop PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/simloop/include)
  target_link_libraries(fzm_navigator_simloop PUBLIC fzm_navigator_core fzm_sim_core PRIVATE PkgConfig::CAIRO)
  fzm_executable(fzm-nav-run NOINSTALL SOURCES simloop/run_main.cpp
    LIBS fzm_navigator_simloop CLI11::CLI11)
  target_compile_definitions(fzm-nav-run PRIVATE
    FZM_NAVIGATOR_DEFAULT_PARAMS="${PROJECT_SOURCE_DIR}/config/navigator.yaml")
endif()
