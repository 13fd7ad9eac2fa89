# fzm-arm: the arm fuzzy controller (chapter §3).
#   core/    fzm_arm_core      no DDS: parameters, link units, superposition,
#                              propagation, arrival/stuck
#   figure/  fzm_arm_figure    Fig. 8-like drawings of a recorded run (Cairo), no DDS
#   dds/     fzm_arm_node      the DDS node: keyed arm topics in, joint commands and status out
#            fzm_arm_recorder  an arm run recorded from the topics (checks, figures)
fzm_library(fzm_arm_core INSTALL
  SOURCES core/src/params.cpp core/src/controller.cpp core/src/session.cpp
  INCLUDE_DIRS core/include
  PUBLIC_LIBS fzm_fuzzy fzm_config)
target_compile_definitions(fzm_arm_core PRIVATE
  FZM_ARM_INSTALLED_CONFIG="${CMAKE_INSTALL_FULL_DATADIR}/fuzzymotion/config/arm.yaml"
  FZM_ARM_SOURCE_CONFIG="${PROJECT_SOURCE_DIR}/config/arm.yaml")

fzm_library(fzm_arm_figure INSTALL
  SOURCES figure/src/figure.cpp
  INCLUDE_DIRS figure/include
  PRIVATE_LIBS PkgConfig::CAIRO)

fzm_library(fzm_arm_node INSTALL
  SOURCES dds/src/node.cpp dds/src/service.cpp
  INCLUDE_DIRS dds/include
  PUBLIC_LIBS fzm_arm_core fzm_app)

# RunRecorder: an arm run recorded from the topics, for checks and figures
# (`fzm run --figure`, the scenario tests).
fzm_library(fzm_arm_recorder INSTALL
  SOURCES dds/src/recorder.cpp
  INCLUDE_DIRS dds/include
  PUBLIC_LIBS fzm_arm_figure fzm_dds)

fzm_executable(fzm-arm SOURCES main.cpp LIBS fzm_arm_node)
