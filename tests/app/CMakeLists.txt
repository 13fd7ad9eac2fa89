# common/app's header-only helpers: the progress line (fzm/app/progress.hpp),
# drawn on a pseudo-terminal and silent elsewhere (unit, no DDS).
fzm_gtest(fzm_app_unit_test SOURCES progress_test.cpp LIBS fzm_app LABELS unit)
