# fzm_run_cli: `fzm run`. A scenario becomes a launcher Deployment
# (scenario_deployment.cpp) that the launcher runs (fzm::launcher::run_deployment);
# readiness arguments come from the topic catalogue (run_record.cpp). Its
# --figure draws with fzm_figures for mobile runs and fzm_arm_recorder's figure
# code for arm runs. This is the composition root: it may link every area.
fzm_library(fzm_run_cli
  SOURCES src/run.cpp src/scenario_deployment.cpp src/run_figure.cpp src/run_record.cpp
  PUBLIC_LIBS fzm_cli_api fzm_figures fzm_sim_core fzm_launcher
  PRIVATE_LIBS fzm_process fzm_dds fzm_figures_msg fzm_arm_recorder)
