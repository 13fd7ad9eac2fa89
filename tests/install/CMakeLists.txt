# Installs the build into a scratch prefix and builds a downstream project
# against it with find_package(fuzzymotion).
add_test(NAME install.find_package
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(install.find_package PROPERTIES LABELS unit TIMEOUT 300)

# deploy/progress.sh: the condensed build progress of deploy/test.sh and demo.sh.
add_test(NAME install.progress_line
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/progress_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(install.progress_line PROPERTIES LABELS unit TIMEOUT 30)
