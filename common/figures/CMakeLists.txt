# Figures of runs in world coordinates (Cairo, no DDS).
#   fzm_figures      plain scene types and the drawing (Fig. 9-like mobile runs)
#   fzm_figures_msg  a scene built from fzm::msg samples (WorldObstacles,
#                    MobileState, CollisionEvent): `fzm run --figure`, `fzm plot`
fzm_library(fzm_figures INSTALL
  SOURCES src/mobile.cpp
  PRIVATE_LIBS PkgConfig::CAIRO)

fzm_library(fzm_figures_msg INSTALL
  SOURCES src/from_msg.cpp
  PUBLIC_LIBS fzm_figures fzm_msgs)
