# Determinism (issue 14): every lockstep run of a scenario bit-identical, on
# a loaded machine. Label `determinism`:
#  - determinism.<scenario>: `fzm run S --repeat 5 --check-expected` while
#    fzm-under-load keeps two busy loops on the CPUs: all five state hashes
#    equal and equal to S's sibling <stem>.expected.json;
#  - fzm_run_repeat_test: the --repeat / --write-expected / --check-expected
#    path of `fzm run` itself, on a scripted scenario.
# repeat_test (label unit) is the tally, the verdict and the expected files
# without DDS (services/cli/run: repeat.hpp, expected.hpp).
fzm_gtest(determinism_repeat_test SOURCES repeat_test.cpp LIBS fzm_run_cli LABELS unit)

fzm_gtest(determinism_fzm_run_repeat_test SOURCES fzm_run_repeat_test.cpp
  LIBS fzm_run_cli fzm_process LABELS determinism TIMEOUT 240)
add_dependencies(determinism_fzm_run_repeat_test fzm fzm-sim fzm-test-controller)

# The load: N busy loops bounded by their own alarm(), PR_SET_PDEATHSIG and
# a parent check, so none outlives a test that fails or times out
# (under_load.cpp). Building it builds every program the scenario tests run.
fzm_executable(fzm-under-load NOINSTALL SOURCES under_load.cpp)
add_dependencies(fzm-under-load fzm fzm-sim fzm-navigator fzm-planner fzm-arm)

# <name> <scenario, relative to scenarios/> <ctest timeout, s>. Five loaded
# runs took 4-12 s on the 2-core development machine (docs/cli.md,
# "Determinism tests"); the timeouts leave room for a slower barrier and a
# busier machine. Each test's processes log to build/tests/determinism/logs/
# <name>/run-<i>/ (kept after a failure, overwritten by the next run).
set(FZM_DETERMINISM_SCENARIOS
  office_exp1      office/exp1.yaml        240
  office_exp2      office/exp2.yaml        240
  office_exp3      office/exp3.yaml        240
  office_exp4      office/exp4.yaml        240
  office_d7_closed office/d7_closed.yaml   300
  office_d7_closed_at_d5 office/d7_closed_at_d5.yaml 300
  office_d7_closed_in_doorway office/d7_closed_in_doorway.yaml 300
  office_d7_walker office/d7_walker.yaml 300
  office_d1_walker office/d1_walker.yaml 300
  office_exp3_split_levels office/exp3_split_levels.yaml 240
  office_two_robots office/two_robots.yaml 300
  arm_adept_a      arm/adept_a.yaml        120
  robuter_local_a  robuter/local_a.yaml    120
  robuter_trap_u   robuter/trap_u.yaml     180
  robuter_trap_u_background robuter/trap_u_background.yaml 180)
list(LENGTH FZM_DETERMINISM_SCENARIOS n)
math(EXPR last "${n} - 1")
foreach(i RANGE 0 ${last} 3)
  math(EXPR j "${i} + 1")
  math(EXPR k "${i} + 2")
  list(GET FZM_DETERMINISM_SCENARIOS ${i} name)
  list(GET FZM_DETERMINISM_SCENARIOS ${j} scenario)
  list(GET FZM_DETERMINISM_SCENARIOS ${k} timeout)
  # The load and the command end before ctest's timeout: fzm-under-load stops
  # the command 15 s before it, each run gives up after a fifth of it.
  math(EXPR under_load_s "${timeout} - 15")
  math(EXPR per_run_s "${timeout} / 5")
  add_test(NAME determinism.${name}
    COMMAND fzm-under-load --busy 2 --max-seconds ${under_load_s} --
            $<TARGET_FILE:fzm> run ${PROJECT_SOURCE_DIR}/scenarios/${scenario}
            --repeat 5 --check-expected --timeout ${per_run_s}
            --logs ${CMAKE_CURRENT_BINARY_DIR}/logs/${name})
  # PROCESSORS 2: the test occupies both cores on purpose; `ctest -j2` runs
  # nothing beside it (beside it, it would still pass, only slower).
  set_tests_properties(determinism.${name} PROPERTIES
    LABELS determinism TIMEOUT ${timeout} PROCESSORS 2)
endforeach()

# The helper's own guarantees: the command's status, --max-seconds, and no
# busy loop left when it is killed with SIGKILL.
fzm_gtest(determinism_under_load_test SOURCES under_load_test.cpp LIBS fzm_process LABELS determinism TIMEOUT 60)
add_dependencies(determinism_under_load_test fzm-under-load)
