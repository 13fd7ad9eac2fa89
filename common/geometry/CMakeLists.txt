# fzm_geometry: the plane geometry every area shares (no DDS) — points,
# poses as rigid transforms, angles, segments, rays and polygons, and their
# Eigen conversions (fzm/geometry/eigen.hpp).
fzm_library(fzm_geometry INSTALL
  SOURCES src/polygon.cpp
  PUBLIC_LIBS Eigen3::Eigen)
