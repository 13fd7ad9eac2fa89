fzm_library(fzm_app INSTALL
  SOURCES src/shutdown.cpp src/heartbeat.cpp src/service.cpp
  PUBLIC_LIBS fzm_dds CLI11::CLI11 spdlog::spdlog Threads::Threads)
target_compile_definitions(fzm_app PRIVATE FZM_VERSION="${PROJECT_VERSION}")
