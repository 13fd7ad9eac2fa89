fzm_library(fzm_navigator_node INSTALL
  SOURCES src/node.cpp src/service.cpp
  PUBLIC_LIBS fzm_navigator_core fzm_app)
target_include_directories(fzm_navigator_node PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>)
target_compile_definitions(fzm_navigator_node PRIVATE
  FZM_NAVIGATOR_DEFAULT_PARAMS="${PROJECT_SOURCE_DIR}/config/navigator.yaml")
