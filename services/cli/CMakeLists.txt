# fzm: the user's command line. main.cpp only wires each area's subcommands;
# each area's commands live in that area's own fzm_<area>_cli library (the
# contract: common/app/cli/include/fzm/app/cli_context.hpp). This is the one
# composition root allowed to link every area (docs/architecture.md).
# (Added from the top-level CMakeLists after every area, so all exist.)
# run/ is `fzm run` (fzm_run_cli): scenario -> deployment -> the launcher.
add_subdirectory(run)
fzm_executable(fzm SOURCES main.cpp LIBS
  fzm_cli_api
  fzm_conform_cli
  fzm_fuzzy_cli
  fzm_dds_cli
  fzm_launch_cli
  fzm_logger_cli
  fzm_planner_cli
  fzm_run_cli
  fzm_security_cli
)
