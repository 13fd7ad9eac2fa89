# Build rules shared by every fuzzymotion target, in one place.

set(FZM_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -Wno-missing-field-initializers -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)

if(FZM_SANITIZE)
  # ASan's instrumentation makes GCC 12 report maybe-uninitialized inside
  # libstdc++ (<regex>, std::function) that the plain build does not see.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
                      -Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
endif()
if(FZM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FZM_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14")
  endif()
  # Every library the fuzz targets link is instrumented for coverage and
  # checked by ASan and UBSan; the targets themselves add -fsanitize=fuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# Linked into every executable of the sanitizer build: the sanitizers'
# default options and leak suppressions, in one place.
set(FZM_SANITIZER_DEFAULTS ${CMAKE_CURRENT_LIST_DIR}/sanitizers/defaults.cpp)

# fzm_executable_defaults(<target>): what every program and test gets.
function(fzm_executable_defaults target)
  fzm_target_defaults(${target})
  if(FZM_SANITIZE)
    target_sources(${target} PRIVATE ${FZM_SANITIZER_DEFAULTS})
  endif()
endfunction()

# fzm_target_defaults(<target>): C++20, the project's warnings, -Werror on request.
function(fzm_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_compile_options(${target} PRIVATE ${FZM_WARNINGS})
  if(FZM_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# fzm_library(<name> [INSTALL] SOURCES ... [INCLUDE_DIRS ...] [PUBLIC_LIBS ...] [PRIVATE_LIBS ...])
# A library whose public headers are under INCLUDE_DIRS (relative to the
# current folder; default: include/, when the library has public headers
# there), installed and exported when INSTALL is given (so
# find_package(fuzzymotion) users can link it). A named include root that
# does not exist is an error, not a silent skip.
function(fzm_library name)
  cmake_parse_arguments(ARG "INSTALL" "" "SOURCES;INCLUDE_DIRS;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  if(NOT ARG_INCLUDE_DIRS AND IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include)
    set(ARG_INCLUDE_DIRS include)
  endif()
  add_library(${name} ${ARG_SOURCES})
  add_library(fuzzymotion::${name} ALIAS ${name})
  fzm_target_defaults(${name})
  foreach(dir IN LISTS ARG_INCLUDE_DIRS)
    if(NOT IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${dir})
      message(FATAL_ERROR "${name}: include root ${CMAKE_CURRENT_SOURCE_DIR}/${dir} does not exist")
    endif()
    target_include_directories(${name} PUBLIC
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/${dir}>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  endforeach()
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_LIBS} PRIVATE ${ARG_PRIVATE_LIBS})
  if(ARG_INSTALL)
    install(TARGETS ${name} EXPORT fuzzymotionTargets
      ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
      LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
    foreach(dir IN LISTS ARG_INCLUDE_DIRS)
      install(DIRECTORY ${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
    endforeach()
  endif()
endfunction()

# fzm_executable(<name> SOURCES ... [LIBS ...]): an installed program.
function(fzm_executable name)
  cmake_parse_arguments(ARG "NOINSTALL" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  fzm_executable_defaults(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  if(NOT ARG_NOINSTALL)
    install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endfunction()

# fzm_gtest(<name> SOURCES ... [LIBS ...] [LABELS ...] [TIMEOUT s] [RUN_SERIAL])
# One ctest entry per TEST, labelled unit / integration / system / faults.
# RUN_SERIAL: ctest runs each of its tests alone (the real-time fault tests:
# their assertions have margins, but a whole parallel suite beside them on
# two cores eats those).
function(fzm_gtest name)
  cmake_parse_arguments(ARG "RUN_SERIAL" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  set(serial FALSE)
  if(ARG_RUN_SERIAL)
    set(serial TRUE)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 60)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  fzm_executable_defaults(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    FZM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FZM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name}
    DISCOVERY_TIMEOUT 30
    PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT} RUN_SERIAL ${serial})
endfunction()
