# fzm_navigator_simloop: the navigator's core driving the simulator's core
# in-process (no DDS), for the navigation-quality benchmark, figures and the
# system tests' reference runs. It joins two areas, so it lives here, with the
# benchmarks, not inside either (docs/architecture.md).
add_library(fzm_navigator_simloop src/simloop.cpp src/clutter.cpp src/collision_class.cpp src/figure.cpp)
fzm_target_defaults(fzm_navigator_simloop)
target_include_directories(fzm_navigator_simloop PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fzm_navigator_simloop PUBLIC fzm_navigator_core fzm_sim_core PRIVATE PkgConfig::CAIRO)
fzm_executable(fzm-nav-run NOINSTALL SOURCES run_main.cpp LIBS fzm_navigator_simloop CLI11::CLI11)
target_compile_definitions(fzm-nav-run PRIVATE
  FZM_NAVIGATOR_DEFAULT_PARAMS="${PROJECT_SOURCE_DIR}/config/navigator.yaml")
