# Unit tests of the fuzzy engine (no DDS). The oracle tests compare with
# fuzzylite 6, a test-only dependency.
fzm_gtest(fuzzy_test
  SOURCES terms_test.cpp engine_test.cpp yaml_test.cpp fll_test.cpp
  LIBS fzm_fuzzy
  LABELS unit)

if(TARGET PkgConfig::FUZZYLITE)
  fzm_gtest(fuzzy_oracle_test
    SOURCES oracle_test.cpp
    LIBS fzm_fuzzy PkgConfig::FUZZYLITE
    LABELS unit
    TIMEOUT 120)
endif()

fzm_gtest(fuzzy_cli_test
  SOURCES cli_test.cpp
  LIBS fzm_fuzzy_cli
  LABELS unit)

# Own binary: it replaces the global operator new to count allocations.
fzm_gtest(fuzzy_alloc_test
  SOURCES alloc_test.cpp
  LIBS fzm_fuzzy
  LABELS unit)
