# fzm-bench-fuzzy: the chapter's controllers in fzm and in fuzzylite 6, same
# binary, same inputs; prints the per-evaluation times and their ratio.
if(TARGET PkgConfig::FUZZYLITE)
  fzm_executable(fzm-bench-fuzzy NOINSTALL SOURCES fuzzy_bench.cpp
    LIBS fzm_fuzzy PkgConfig::FUZZYLITE benchmark::benchmark fzm_bench_common)
  target_compile_definitions(fzm-bench-fuzzy PRIVATE FZM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
