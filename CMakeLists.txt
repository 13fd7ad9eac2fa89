cmake_minimum_required(VERSION 3.25)
project(fuzzymotion
  VERSION 0.1.0
  DESCRIPTION "Hierarchical fuzzy motion planning for arms and mobile robots over DDS"
  LANGUAGES C CXX)

option(FZM_BUILD_TESTS "Build the test suite" ON)
option(FZM_BUILD_BENCHMARKS "Build the benchmarks (Google Benchmark, fuzzylite, Boost.Graph peers)" ON)
option(FZM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FZM_WERROR "Treat warnings as errors" OFF)
option(FZM_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; build target fzm_fuzzers)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(FZM_CCACHE ccache)
if(FZM_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${FZM_CCACHE})
endif()

# Every program lands in build/bin, so tests and tools find each other
# (fzm::testing::command_for) without knowing the source layout.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(FzmBuild)

# Dependencies: all from Debian's archive, installed by deploy/setup.sh.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fcl REQUIRED)
find_package(octomap REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
# Function terms of the fuzzy engine (common/fuzzy).
pkg_check_modules(MUPARSER REQUIRED IMPORTED_TARGET muparser)
find_program(FASTDDSGEN fastddsgen REQUIRED)

if(FZM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(FZM_BUILD_TESTS OR FZM_BUILD_BENCHMARKS)
  # Test oracles and benchmark peers only: the product never links these.
  pkg_check_modules(FUZZYLITE IMPORTED_TARGET fuzzylite)
  find_package(Boost 1.74 COMPONENTS graph)
endif()
if(FZM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(sim)
add_subdirectory(services)
add_subdirectory(deploy)
add_subdirectory(services/cli)  # last: links every area's fzm_<area>_cli
if(FZM_BUILD_TESTS OR FZM_BUILD_BENCHMARKS)
  add_subdirectory(bench/simloop)  # navigator core + sim core in-process: tests and benchmarks
endif()
if(FZM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
# Examples against other libraries (examples/CMakeLists.txt): each only when
# its library is installed, e.g. the Cyclone DDS navigator.
add_subdirectory(examples)
if(FZM_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
if(FZM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# Shipped data: controller files, scenarios, deployment files, IDL.
install(DIRECTORY config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/fuzzymotion/config OPTIONAL)
install(DIRECTORY scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/fuzzymotion/scenarios OPTIONAL)

include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/fuzzymotionConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/fuzzymotionConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fuzzymotion)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/fuzzymotionConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(EXPORT fuzzymotionTargets NAMESPACE fuzzymotion::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fuzzymotion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/fuzzymotionConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/fuzzymotionConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fuzzymotion)
