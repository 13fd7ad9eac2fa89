# fzm_sim_cli: `fzm run`.
fzm_library(fzm_sim_cli
  SOURCES src/run.cpp
  PUBLIC_LIBS fzm_cli_api
  PRIVATE_LIBS fzm_sim_core fzm_process)
