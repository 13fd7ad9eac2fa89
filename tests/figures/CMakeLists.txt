# fzm_figures / fzm_figures_msg: drawn scenes read back pixel by pixel (no DDS).
fzm_gtest(test_figures SOURCES test_figures.cpp LIBS fzm_figures_msg PkgConfig::CAIRO LABELS unit)
