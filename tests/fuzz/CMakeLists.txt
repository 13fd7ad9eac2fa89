# libFuzzer targets, one per loader (issue 15): built with FZM_FUZZ=ON by
# clang only, in a build of their own (deploy/test.sh: build-fuzz/), each run
# for FZM_FUZZ_SECONDS as a ctest (label fuzz) from a corpus seeded with the
# shipped files. A crash, a leak, undefined behaviour or an input slower than
# -timeout fails the test; the input is written to build-fuzz/tests/fuzz/ as
# crash-*/timeout-*: make it a unit test of the loader's area.
#
# A long campaign by hand (tests/fuzz/README.md):
#   build-fuzz/bin/fuzz_world -runs=1000000 build-fuzz/tests/fuzz/corpus/fuzz_world
set(FZM_FUZZ_SECONDS 10 CACHE STRING "seconds each fuzz target runs as a test")

add_custom_target(fzm_fuzzers)

# fzm_fuzzer(<name> SOURCES ... LIBS ... SEEDS <files> [PREFIX <char>])
# PREFIX is put before each seed's text (a target whose first byte picks the
# format). A target that defines LLVMFuzzerInitialize may write seeds of its
# own when FZM_FUZZ_WRITE_SEEDS names a folder: it is run so after each build.
function(fzm_fuzzer name)
  cmake_parse_arguments(ARG "WRITES_SEEDS" "PREFIX" "SOURCES;LIBS;SEEDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  fzm_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE FZM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(fzm_fuzzers ${name})
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
  file(MAKE_DIRECTORY ${corpus})
  foreach(seed IN LISTS ARG_SEEDS)
    file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${seed})
    string(REPLACE "/" "_" flat ${rel})
    if(ARG_PREFIX)
      file(READ ${seed} text)
      file(WRITE ${corpus}/${flat} "${ARG_PREFIX}${text}")
    else()
      configure_file(${seed} ${corpus}/${flat} COPYONLY)
    endif()
  endforeach()
  if(ARG_WRITES_SEEDS)
    add_custom_command(TARGET ${name} POST_BUILD
      COMMAND ${CMAKE_COMMAND} -E env FZM_FUZZ_WRITE_SEEDS=${corpus} $<TARGET_FILE:${name}>
      COMMENT "seeds of ${name}" VERBATIM)
  endif()
  # -timeout: an input slower than this is a hang; -rss_limit_mb: a runaway allocation.
  add_test(NAME Fuzz.${name}
    COMMAND ${name} -max_total_time=${FZM_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
            -print_final_stats=1 -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/ ${corpus}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  math(EXPR limit "${FZM_FUZZ_SECONDS} * 3 + 120")
  set_tests_properties(Fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT ${limit})
endfunction()

file(GLOB scenario_seeds ${PROJECT_SOURCE_DIR}/scenarios/*/*.yaml ${PROJECT_SOURCE_DIR}/scenarios/*/*/*.yaml)
list(FILTER scenario_seeds EXCLUDE REGEX "/map\\.yaml$")
fzm_fuzzer(fuzz_world SOURCES fuzz_world.cpp LIBS fzm_sim_core SEEDS ${scenario_seeds})

fzm_fuzzer(fuzz_planner_map SOURCES fuzz_planner_map.cpp LIBS fzm_planner_map
  SEEDS ${PROJECT_SOURCE_DIR}/scenarios/office/map.yaml)
fzm_fuzzer(fuzz_navigator_params SOURCES fuzz_navigator_params.cpp LIBS fzm_navigator_core
  SEEDS ${PROJECT_SOURCE_DIR}/config/navigator.yaml)
fzm_fuzzer(fuzz_arm_params SOURCES fuzz_arm_params.cpp LIBS fzm_arm_core
  SEEDS ${PROJECT_SOURCE_DIR}/config/arm.yaml)
fzm_fuzzer(fuzz_planner_params SOURCES fuzz_planner_params.cpp LIBS fzm_planner_geometric
  SEEDS ${PROJECT_SOURCE_DIR}/config/planner.yaml)
file(GLOB deployment_seeds ${PROJECT_SOURCE_DIR}/deploy/*.yaml)
fzm_fuzzer(fuzz_deployment SOURCES fuzz_deployment.cpp LIBS fzm_launcher SEEDS ${deployment_seeds})

file(GLOB controller_seeds ${PROJECT_SOURCE_DIR}/config/controllers/*.yaml)
file(GLOB fll_seeds ${PROJECT_SOURCE_DIR}/tests/fuzzy/data/*.fll)
fzm_fuzzer(fuzz_fuzzy SOURCES fuzz_fuzzy.cpp LIBS fzm_fuzzy SEEDS ${controller_seeds} PREFIX 0 WRITES_SEEDS)
# The FLL files of the tests, prefixed '1' (odd: FLL).
foreach(seed IN LISTS fll_seeds)
  get_filename_component(base ${seed} NAME)
  file(READ ${seed} text)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/corpus/fuzz_fuzzy/tests_fuzzy_data_${base} "1${text}")
endforeach()

file(GLOB idl_seeds ${PROJECT_SOURCE_DIR}/idl/*.idl)
fzm_fuzzer(fuzz_idl SOURCES fuzz_idl.cpp LIBS fzm_logger_core SEEDS ${idl_seeds})
fzm_fuzzer(fuzz_cdr SOURCES fuzz_cdr.cpp LIBS fzm_logger_core fzm_idl_sources WRITES_SEEDS)
