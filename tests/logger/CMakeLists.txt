# Logger tests: unit (core, no DDS), integration (real processes over DDS).
fzm_gtest(fzm_logger_unit_test
  SOURCES cdr_test.cpp store_test.cpp format_test.cpp lockstep_replay_unit_test.cpp progress_test.cpp
  LIBS fzm_logger_core fzm_dds
  LABELS unit)

fzm_gtest(fzm_logger_integration_test
  SOURCES record_test.cpp replay_test.cpp
  LIBS fzm_logger_core fzm_test_harness fzm_conform
  LABELS integration
  TIMEOUT 180)
add_dependencies(fzm_logger_integration_test fzm-logger fzm-logger-pub fzm)

# Faults (issue 15): the logger SIGKILLed mid-mission under `fzm launch`, in real time.
fzm_gtest(fzm_logger_fault_test
  SOURCES fault_test.cpp
  LIBS fzm_logger_core fzm_test_harness
  LABELS faults
  TIMEOUT 300
  RUN_SERIAL)
add_dependencies(fzm_logger_fault_test fzm fzm-logger fzm-sim fzm-planner fzm-navigator)

# MCAP read-back by the official TypeScript libraries under Node: the
# packages are installed into the build tree by a fixture (npm ci from the
# committed lock file), then the exported file is checked message by message.
fzm_executable(fzm-logger-mcap-fixture NOINSTALL SOURCES mcap_fixture.cpp LIBS fzm_logger_dds)
find_program(FZM_NODE node)
find_program(FZM_NPM npm)
if(FZM_NODE AND FZM_NPM)
  set(mcap_dir ${CMAKE_CURRENT_BINARY_DIR}/mcap)
  foreach(f package.json package-lock.json check_mcap.mjs)
    configure_file(mcap/${f} ${mcap_dir}/${f} COPYONLY)
  endforeach()
  add_test(NAME LoggerMcap.InstallOfficialReaders
    COMMAND ${FZM_NPM} ci --no-audit --no-fund --prefer-offline
    WORKING_DIRECTORY ${mcap_dir})
  set_tests_properties(LoggerMcap.InstallOfficialReaders PROPERTIES
    FIXTURES_SETUP fzm_logger_npm LABELS integration TIMEOUT 300)
  add_test(NAME LoggerMcap.OfficialReadersDecodeEveryTopicType
    COMMAND sh -c "\"$0\" \"$1\" && \"$2\" \"$3\" \"$1/all.mcap\" \"$1/expected.json\""
            $<TARGET_FILE:fzm-logger-mcap-fixture> ${mcap_dir}/out ${FZM_NODE} ${mcap_dir}/check_mcap.mjs)
  set_tests_properties(LoggerMcap.OfficialReadersDecodeEveryTopicType PROPERTIES
    FIXTURES_REQUIRED fzm_logger_npm LABELS integration TIMEOUT 120)
else()
  message(WARNING "node/npm not found: the MCAP read-back test is not built")
endif()

# `fzm plot`: record-to-figure extraction and drawing from a store-written
# recording (unit, no DDS).
fzm_gtest(fzm_logger_plot_test
  SOURCES plot_test.cpp
  LIBS fzm_logger_plot PkgConfig::CAIRO
  LABELS unit)

# The logger with real services: `fzm run --record` (fzm-sim + fzm-navigator
# in lockstep) drawn by `fzm plot`, and replayed into a fresh fzm-navigator.
fzm_gtest(fzm_logger_run_test
  SOURCES run_test.cpp complete_test.cpp
  LIBS fzm_logger_plot fzm_dds fzm_sim_core fzm_test_harness PkgConfig::CAIRO
  LABELS system
  TIMEOUT 300)
add_dependencies(fzm_logger_run_test fzm fzm-sim fzm-navigator fzm-arm fzm-logger)

# `fzm replay --lockstep`: recorded lockstep runs (office mission, Robuter)
# replayed step by step into fresh fzm-planner / fzm-navigator processes.
fzm_gtest(fzm_logger_lockstep_replay_test
  SOURCES lockstep_replay_test.cpp
  LIBS fzm_logger_core fzm_sim_core fzm_test_harness
  LABELS system
  TIMEOUT 240)
add_dependencies(fzm_logger_lockstep_replay_test fzm fzm-sim fzm-navigator fzm-planner fzm-logger)
