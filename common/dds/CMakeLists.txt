fzm_library(fzm_dds INSTALL
  SOURCES src/participant.cpp src/qos.cpp src/domain.cpp
  PUBLIC_LIBS fzm_msgs fastrtps fastcdr spdlog::spdlog)
