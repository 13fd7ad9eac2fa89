# fzm-bench-arm: one control step of the 3-link arm (3 units, left and right
# passes, superposition) with fzm_arm_core and with fuzzylite 6 engines built
# from the same controller files' FLL export; same inputs, same run; prints
# both times, their ratio and the largest difference of the commands.
if(TARGET PkgConfig::FUZZYLITE)
  fzm_executable(fzm-bench-arm NOINSTALL SOURCES arm_bench.cpp
    LIBS fzm_arm_core PkgConfig::FUZZYLITE benchmark::benchmark fzm_bench_common)
  target_compile_definitions(fzm-bench-arm PRIVATE FZM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
