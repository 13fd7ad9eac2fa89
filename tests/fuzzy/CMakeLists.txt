# Unit tests of the fuzzy engine (no DDS). The oracle tests compare with
# fuzzylite 6, a test-only dependency.
fzm_gtest(fuzzy_test
  SOURCES terms_test.cpp engine_test.cpp yaml_test.cpp
  LIBS fzm_fuzzy
  LABELS unit)
