# fzm_sim_core: the simulator without DDS — world and scenario files, the
# OctoMap of static geometry, FCL proximity and collision, the robots, goals,
# the state hash and the lockstep barrier.
fzm_library(fzm_sim_core INSTALL
  SOURCES src/world.cpp src/world_loader.cpp src/scenario_loader.cpp src/world_model.cpp src/robots.cpp
          src/simulation.cpp src/pedestrians.cpp src/summary.cpp src/lockstep.cpp
  PUBLIC_LIBS Eigen3::Eigen fzm_geometry fzm_config fzm_lockstep
  PRIVATE_LIBS fcl octomap yaml-cpp spdlog::spdlog)
