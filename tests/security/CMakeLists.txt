# tests/security: DDS Security (issue 17 items 4 and 6; docs/deploy.md "DDS Security").
#   unit:     the roles' allow-lists against the catalogue's text, the documents, `fzm security init|add|check`
#   security: the secured system runs; intruders (no identity, a self-made CA, no permission, forged permissions,
#             an expired certificate, a certificate of another CA) are refused. Each a ctest, label `security`.
fzm_gtest(fzm_security_unit_test SOURCES unit_test.cpp LIBS fzm_security fzm_contract LABELS unit TIMEOUT 60)

fzm_executable(fzm-security-probe NOINSTALL SOURCES probe.cpp LIBS fzm_dds CLI11::CLI11 spdlog::spdlog)
fzm_gtest(fzm_security_test SOURCES security_test.cpp
  LIBS fzm_test_harness fzm_security fzm_process LABELS security TIMEOUT 60)
add_dependencies(fzm_security_test fzm-security-probe fzm-sim fzm-navigator)
