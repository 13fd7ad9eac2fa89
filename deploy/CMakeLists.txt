# deploy: deployment files (*.yaml, format in docs/launch.md), the Fast DDS
# profiles they name (profiles/*.xml, docs/deploy.md), set-up and run
# scripts, and the launcher behind `fzm launch`.
add_subdirectory(launcher)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/fuzzymotion/deploy
  FILES_MATCHING PATTERN "*.yaml" PATTERN "*.xml" PATTERN "launcher" EXCLUDE)
