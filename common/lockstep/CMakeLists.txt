# fzm_lockstep: the participant's side of the lockstep protocol (stamping
# outputs, manifests, holding inputs until their step) as plain data, no DDS.
fzm_library(fzm_lockstep INSTALL SOURCES src/lockstep.cpp)
