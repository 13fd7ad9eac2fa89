# fzm-bench-navigator-step: one navigator step for 16 and 64 beams, beside
# the same step with fuzzylite 6 engines from the same files (same run).
if(TARGET PkgConfig::FUZZYLITE)
  fzm_executable(fzm-bench-navigator-step NOINSTALL SOURCES step_bench.cpp
    LIBS fzm_navigator_core PkgConfig::FUZZYLITE benchmark::benchmark)
  target_compile_definitions(fzm-bench-navigator-step PRIVATE FZM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
