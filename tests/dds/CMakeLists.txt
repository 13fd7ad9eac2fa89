fzm_executable(fzm-test-peer NOINSTALL SOURCES peer.cpp LIBS fzm_app)

fzm_gtest(fzm_dds_unit_test SOURCES unit_test.cpp endpoint_graph_test.cpp profile_test.cpp LIBS fzm_dds LABELS unit)

fzm_gtest(fzm_dds_integration_test SOURCES integration_test.cpp
  LIBS fzm_test_harness fzm_dds LABELS integration TIMEOUT 60)
add_dependencies(fzm_dds_integration_test fzm-test-peer)

# Nothing leaves the host: RTPS/IGMP capture on every non-loopback interface
# while the latency harness (a benchmark target) and a service run.
if(FZM_BUILD_BENCHMARKS)
add_test(NAME dds.no_traffic_off_loopback
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/no_leak_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(dds.no_traffic_off_loopback PROPERTIES
  LABELS integration TIMEOUT 120 SKIP_RETURN_CODE 77 RESOURCE_LOCK network_capture)
endif()
