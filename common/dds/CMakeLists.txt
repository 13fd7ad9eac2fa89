fzm_library(fzm_dds INSTALL
  SOURCES src/participant.cpp src/discovery.cpp src/endpoint_graph.cpp src/profile.cpp src/qos.cpp src/domain.cpp src/domain_lease.cpp src/shm_ports.cpp
  PUBLIC_LIBS fzm_contract fzm_geometry fzm_lockstep fzm_msgs fastrtps fastcdr spdlog::spdlog)

# `fzm contracts`: the catalogue on the command line.
add_library(fzm_dds_cli cli/contracts_command.cpp)
fzm_target_defaults(fzm_dds_cli)
target_include_directories(fzm_dds_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(fzm_dds_cli PUBLIC fzm_dds fzm_cli_api)
