fzm_library(fzm_navigator_core INSTALL
  SOURCES src/scan.cpp src/params.cpp src/controllers.cpp src/behavior.cpp src/navigator.cpp
          src/occupancy_memory.cpp src/grid_planner.cpp src/planned_escape.cpp src/platform.cpp
          src/tracker.cpp
  PUBLIC_LIBS fzm_fuzzy fzm_geometry fzm_config)
