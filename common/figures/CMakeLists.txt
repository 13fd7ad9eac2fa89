# Figures of runs in world coordinates, on one Cairo canvas (src/canvas.hpp), no DDS.
#   fzm_figures      plain scene types and their drawing: mobile runs (Fig. 9-like),
#                    plans (the mobile scene with map sectors and routes, Fig. 10-like),
#                    arm runs (Fig. 8-like)
#   fzm_figures_msg  scenes built from the contract's messages (WorldObstacles,
#                    MobileState, CollisionEvent, Plan, TopologicalMap,
#                    RobotDescription): `fzm plot`, `fzm run --figure`, fzm-mission-watch
fzm_library(fzm_figures INSTALL
  SOURCES src/canvas.cpp src/mobile.cpp src/arm.cpp
  PRIVATE_LIBS PkgConfig::CAIRO)

fzm_library(fzm_figures_msg INSTALL
  SOURCES src/from_msg.cpp
  PUBLIC_LIBS fzm_figures fzm_msgs)
