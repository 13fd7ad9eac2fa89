# fzm_run_cli: `fzm run`. A scenario becomes a launcher Deployment
# (scenario_deployment.cpp) that the launcher runs (fzm::launcher::run_deployment);
# readiness arguments come from the topic catalogue (run_record.cpp). Its
# --figure records the run and draws it with `fzm plot` (run_figure.hpp).
# --repeat, --check-expected, --write-expected: repeat.cpp (the tally and
# the verdict) and expected.cpp (<stem>.expected.json), both without DDS.
# This is the composition root: it may link every area.
fzm_library(fzm_run_cli
  SOURCES src/run.cpp src/scenario_deployment.cpp src/run_figure.cpp src/run_record.cpp src/repeat.cpp
          src/expected.cpp
  PUBLIC_LIBS fzm_cli_api fzm_figures fzm_sim_core fzm_launcher
  PRIVATE_LIBS fzm_process fzm_dds fzm_app fzm_planner_levels yaml-cpp)
