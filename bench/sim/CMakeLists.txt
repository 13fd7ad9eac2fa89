# Simulator step cost beside its bare peers (OctoMap castRay, one FCL distance).
fzm_executable(fzm-bench-sim NOINSTALL SOURCES bench_sim.cpp LIBS fzm_sim_core benchmark::benchmark fcl octomap)
target_compile_definitions(fzm-bench-sim PRIVATE FZM_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
