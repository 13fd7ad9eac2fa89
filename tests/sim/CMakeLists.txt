# Simulator tests: unit (core, no DDS), integration (fzm-sim with a scripted
# controller over DDS, lockstep, determinism), system (`fzm run`).
fzm_gtest(test_sim_core SOURCES test_sim_core.cpp test_limits.cpp test_kinematics.cpp test_movers.cpp LIBS fzm_sim_core yaml-cpp LABELS unit)
fzm_gtest(test_lockstep SOURCES test_lockstep.cpp LIBS fzm_sim_core spdlog::spdlog LABELS unit)
fzm_gtest(test_sim_scenarios SOURCES test_scenarios.cpp LIBS fzm_sim_core LABELS unit TIMEOUT 120)
fzm_executable(fzm-test-controller NOINSTALL SOURCES test_controller.cpp LIBS fzm_app)
fzm_gtest(test_sim_node SOURCES test_sim_node.cpp LIBS fzm_sim_core fzm_test_harness fzm_dds fzm_conform
  LABELS integration TIMEOUT 180)
add_dependencies(test_sim_node fzm-sim fzm-test-controller)
fzm_gtest(test_fzm_run SOURCES test_fzm_run.cpp LIBS fzm_run_cli fzm_sim_core fzm_process fzm_dds
  LABELS system TIMEOUT 240)
add_dependencies(test_fzm_run fzm fzm-sim fzm-test-controller)
fzm_gtest(test_fzm_run_figure SOURCES test_fzm_run_figure.cpp
  LIBS fzm_run_cli fzm_sim_core PkgConfig::CAIRO SQLite::SQLite3 LABELS system TIMEOUT 300)
add_dependencies(test_fzm_run_figure fzm fzm-sim fzm-test-controller)
foreach(bin fzm-logger fzm-navigator fzm-planner)
  if(TARGET ${bin})
    add_dependencies(test_fzm_run_figure ${bin})
  endif()
endforeach()
