# deploy: deployment files (*.yaml, format in docs/launch.md), set-up and run
# scripts, and the launcher behind `fzm launch`.
add_subdirectory(launcher)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/fuzzymotion/deploy
  FILES_MATCHING PATTERN "*.yaml" PATTERN "launcher" EXCLUDE)
