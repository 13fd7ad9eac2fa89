# fzm_sim_cli: `fzm run` (and its --figure: fzm_figures for mobile runs,
# fzm_arm_recorder's figure code for arm runs).
fzm_library(fzm_sim_cli
  SOURCES src/run.cpp src/run_figure.cpp src/run_record.cpp
  PUBLIC_LIBS fzm_cli_api fzm_figures fzm_sim_core
  PRIVATE_LIBS fzm_process fzm_dds fzm_figures_msg fzm_arm_recorder)
