# Unit tests of the shared plane geometry (no DDS), against hand-computed values.
fzm_gtest(geometry_test SOURCES geometry_test.cpp LIBS fzm_geometry LABELS unit)
