# Simulator tests: unit (core, no DDS), integration (fzm-sim with a scripted
# controller over DDS, lockstep, determinism), system (`fzm run`).
fzm_gtest(test_sim_core SOURCES test_sim_core.cpp LIBS fzm_sim_core LABELS unit)
fzm_gtest(test_sim_scenarios SOURCES test_scenarios.cpp LIBS fzm_sim_core LABELS unit TIMEOUT 120)
