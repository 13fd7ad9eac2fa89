# fzm_sim_node: fzm-sim's DDS edge (clock, lockstep, publishing and subscribing).
fzm_library(fzm_sim_node INSTALL
  SOURCES src/node.cpp src/description.cpp
  PUBLIC_LIBS fzm_sim_core fzm_app fzm_dds
  PRIVATE_LIBS spdlog::spdlog)
