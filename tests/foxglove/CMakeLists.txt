# fzm-foxglove: the core without DDS (unit), and the bridge with real
# processes checked by Foxglove's own TypeScript libraries under Node
# (system): the packages are installed into the build tree by a fixture
# (npm ci from the committed lock file; deploy/setup.sh fills npm's cache).
fzm_gtest(fzm_foxglove_unit_test
  SOURCES core_test.cpp
  LIBS fzm_foxglove_core
  LABELS unit)

find_program(FZM_NODE node)
find_program(FZM_NPM npm)
# The page test's browser; when it is missing the test fails and says so
# (it also looks on the PATH at run time).
find_program(FZM_CHROMIUM NAMES chromium chromium-browser)
if(FZM_NODE AND FZM_NPM)
  set(check_dir ${CMAKE_CURRENT_BINARY_DIR}/check)
  foreach(f package.json package-lock.json check_bridge.mjs check_page.mjs)
    configure_file(${f} ${check_dir}/${f} COPYONLY)
  endforeach()
  add_test(NAME FoxgloveBridge.InstallOfficialClient
    COMMAND ${FZM_NPM} ci --no-audit --no-fund --prefer-offline
    WORKING_DIRECTORY ${check_dir})
  set_tests_properties(FoxgloveBridge.InstallOfficialClient PROPERTIES
    FIXTURES_SETUP fzm_foxglove_npm LABELS system TIMEOUT 300)

  # fzm_gtest's rules, with the npm fixture.
  add_executable(fzm_foxglove_system_test bridge_test.cpp)
  fzm_executable_defaults(fzm_foxglove_system_test)
  target_link_libraries(fzm_foxglove_system_test PRIVATE fzm_logger_core fzm_test_harness GTest::gtest GTest::gtest_main)
  target_compile_definitions(fzm_foxglove_system_test PRIVATE
    FZM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FZM_NODE="${FZM_NODE}" FZM_FOXGLOVE_CHECK_DIR="${check_dir}"
    FZM_CHROMIUM="${FZM_CHROMIUM}" FZM_FOXGLOVE_PAGE_PNG="${CMAKE_CURRENT_BINARY_DIR}/foxglove_page.png")
  add_dependencies(fzm_foxglove_system_test fzm-foxglove fzm fzm-sim fzm-navigator fzm-logger)
  gtest_discover_tests(fzm_foxglove_system_test
    DISCOVERY_TIMEOUT 30
    PROPERTIES LABELS system TIMEOUT 400 FIXTURES_REQUIRED fzm_foxglove_npm)
else()
  message(WARNING "node/npm not found: the Foxglove bridge's system test is not built")
endif()
