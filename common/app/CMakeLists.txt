fzm_library(fzm_app INSTALL
  SOURCES src/shutdown.cpp src/heartbeat.cpp src/service.cpp src/params_option.cpp
  PUBLIC_LIBS fzm_dds fzm_config CLI11::CLI11 spdlog::spdlog Threads::Threads)
target_compile_definitions(fzm_app PRIVATE FZM_VERSION="${PROJECT_VERSION}")

# fzm_cli_api: the contract between `fzm` and the areas that give it
# subcommands (fzm/app/cli_context.hpp). Header-only, no DDS, its own
# include root so a DDS-free library can link it.
add_library(fzm_cli_api INTERFACE)
add_library(fuzzymotion::fzm_cli_api ALIAS fzm_cli_api)
target_include_directories(fzm_cli_api INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/cli/include>)
target_link_libraries(fzm_cli_api INTERFACE CLI11::CLI11)
