# The system across "hosts" (issue 17): Linux network namespaces on a bridge
# in a namespace of its own, so nothing touches this machine's interfaces;
# skipped (exit 77, with the reason) where namespaces cannot be made.
add_test(NAME multihost.exp3_discovery_server
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/multihost_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR})
set_tests_properties(multihost.exp3_discovery_server PROPERTIES
  LABELS multihost TIMEOUT 300 SKIP_RETURN_CODE 77)
# ...and every host dropping 5 % of the packets it sends: the same hash (the
# rate against the lossless run is measured by bench/multihost/loss_ratio.sh).
add_test(NAME multihost.exp3_discovery_server_5pct_loss
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/multihost_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR} 0.05)
set_tests_properties(multihost.exp3_discovery_server_5pct_loss PROPERTIES
  LABELS multihost TIMEOUT 300 SKIP_RETURN_CODE 77)
# Real time at 20 Hz with 5 % loss on every link: the share of steps the
# navigator answered within their step (two systems of 400 steps at once, ~30 s).
add_test(NAME multihost.realtime_20hz_5pct_loss
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/realtime_loss_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR})
set_tests_properties(multihost.realtime_20hz_5pct_loss PROPERTIES
  LABELS multihost TIMEOUT 200 SKIP_RETURN_CODE 77)
