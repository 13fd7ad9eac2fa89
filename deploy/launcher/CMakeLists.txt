# The launcher: deployment files, supervision policy and the poll loop
# (fzm_launcher, no DDS), and the `fzm launch` / `fzm status` subcommands with
# the DDS heartbeat edge (fzm_launch_cli).
fzm_library(fzm_launcher
  SOURCES src/deployment.cpp src/supervisor.cpp src/status_table.cpp src/runtime.cpp
  PUBLIC_LIBS fzm_process fzm_config
  PRIVATE_LIBS yaml-cpp)

fzm_library(fzm_launch_cli
  SOURCES src/cli/launch_cli.cpp src/cli/heartbeat_watch.cpp
  PUBLIC_LIBS fzm_launcher fzm_cli_api
  PRIVATE_LIBS fzm_app fzm_dds)
