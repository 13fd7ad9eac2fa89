# common/lockstep: stamping, manifests, held inputs (no DDS).
fzm_gtest(lockstep_test SOURCES lockstep_test.cpp LIBS fzm_lockstep LABELS unit)
