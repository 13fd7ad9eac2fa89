fzm_executable(fzm-test-peer NOINSTALL SOURCES peer.cpp LIBS fzm_app)

fzm_gtest(fzm_dds_unit_test SOURCES unit_test.cpp LIBS fzm_dds LABELS unit)

fzm_gtest(fzm_dds_integration_test SOURCES integration_test.cpp
  LIBS fzm_test_harness fzm_dds LABELS integration TIMEOUT 60)
add_dependencies(fzm_dds_integration_test fzm-test-peer)
