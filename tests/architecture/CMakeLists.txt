# The layering rules of docs/architecture.md, checked on the source tree
# (check_layers.sh), and the checker's own behaviour on made-up trees.
add_test(NAME Architecture.Layering
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.sh --root ${PROJECT_SOURCE_DIR}
          --known ${CMAKE_CURRENT_SOURCE_DIR}/known_violations.txt)
add_test(NAME Architecture.LayeringCheckCatchesViolations COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/selftest.sh)
set_tests_properties(Architecture.Layering Architecture.LayeringCheckCatchesViolations
  PROPERTIES LABELS "unit;architecture" TIMEOUT 120)
