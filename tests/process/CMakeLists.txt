fzm_gtest(fzm_process_test SOURCES child_test.cpp binaries_test.cpp LIBS fzm_process LABELS unit TIMEOUT 60)
