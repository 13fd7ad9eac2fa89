# `fzm conform` as a user runs it: the project's navigator passes, a
# deliberately broken one fails naming the clause, usage errors exit 2.
fzm_gtest(conform_cli_test SOURCES conform_cli_test.cpp
  LIBS fzm_test_harness LABELS integration TIMEOUT 120)
add_dependencies(conform_cli_test fzm fzm-navigator fzm-sim)
