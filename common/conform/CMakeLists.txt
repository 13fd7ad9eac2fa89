# The conformance kit (issue 16): a role's contract as clauses, checked over
# DDS against any program with the project's test double on the other side.
# fzm_conform: the clauses and the runner; fzm_conform_cli: `fzm conform`.
fzm_library(fzm_conform INSTALL
  SOURCES src/clause.cpp src/roles.cpp src/navigator.cpp src/arm.cpp src/planner.cpp
    src/simulator.cpp src/logger.cpp
  PUBLIC_LIBS fzm_dds fzm_process fzm_lockstep spdlog::spdlog
  PRIVATE_LIBS SQLite::SQLite3)

add_library(fzm_conform_cli cli/conform_command.cpp)
fzm_target_defaults(fzm_conform_cli)
target_include_directories(fzm_conform_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(fzm_conform_cli PUBLIC fzm_conform fzm_cli_api)
