# fzm_sim_cli: `fzm run` (its --figure records the run and draws it with
# `fzm plot`: run_figure.hpp).
fzm_library(fzm_sim_cli
  SOURCES src/run.cpp src/run_figure.cpp src/run_record.cpp
  PUBLIC_LIBS fzm_cli_api fzm_figures fzm_sim_core
  PRIVATE_LIBS fzm_process fzm_dds)
