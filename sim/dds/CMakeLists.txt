# fzm_sim_node: fzm-sim's DDS edge. node.cpp the step loop and its waits,
# endpoints.cpp the writers and readers, publish.cpp what goes out each step,
# convert.cpp sim <-> message conversions.
fzm_library(fzm_sim_node INSTALL
  SOURCES src/node.cpp src/endpoints.cpp src/publish.cpp src/convert.cpp src/description.cpp
  PUBLIC_LIBS fzm_sim_core fzm_app fzm_dds
  PRIVATE_LIBS spdlog::spdlog)
