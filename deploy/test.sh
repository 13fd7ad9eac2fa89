#!/usr/bin/env bash
# The project's test command (CI runs exactly this through .ci/run):
# install what is missing, configure, build, run the whole test suite.
#
#   deploy/test.sh                 # Release-with-debug-info (line tables) build in build/
#   FZM_SANITIZE=1 deploy/test.sh  # ASan+UBSan build in build-asan/
#   FZM_TEST_JOBS=4 deploy/test.sh # ctest parallelism (default: nproc)
#   FZM_FUZZ=0 deploy/test.sh      # without the fuzz targets (build-fuzz/, clang)
#   FZM_FUZZ_SECONDS=60 deploy/test.sh  # each fuzz target's run (default 10 s)
#
# Exits non-zero on any failure. Also removes stale Fast DDS shared-memory
# segments a crashed earlier run may have left in /dev/shm.
set -euo pipefail
cd "$(dirname "$0")/.."
# The configure and build steps show a condensed progress line; their whole
# output is in <build>/configure.log and <build>/build.log.
source deploy/progress.sh

deploy/setup.sh

jobs=$(nproc)
build=build
# -g1 (line tables: backtraces and sanitizer reports keep file:line, no
# variable info): measured, a Fast DDS-heavy file compiles in 13.7 s instead
# of 19.1 s with -g, and the whole build must fit CI's 30 minutes.
cmake_args=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG"
  -DFZM_BUILD_TESTS=ON -DFZM_BUILD_BENCHMARKS=ON -DFZM_WERROR=ON)
if [[ "${FZM_SANITIZE:-0}" == 1 ]]; then
  build=build-asan
  cmake_args+=(-DFZM_SANITIZE=ON -DFZM_BUILD_BENCHMARKS=OFF)
  # The sanitizers' defaults and leak suppressions are linked into every
  # program and test (cmake/sanitizers/defaults.cpp); abort on the first
  # report so a child process's finding fails its test too.
  export ASAN_OPTIONS=abort_on_error=1
fi

mkdir -p "$build"
progress_run configure "$build/configure.log" cmake -S . -B "$build" "${cmake_args[@]}"
progress_run build "$build/build.log" cmake --build "$build" -j "$jobs"

fastdds shm clean >/dev/null 2>&1 || true
(cd "$build" && ctest --output-on-failure -j "${FZM_TEST_JOBS:-$jobs}" --timeout 600)

# The fuzz targets (tests/fuzz, issue 15): clang's libFuzzer with ASan and
# UBSan, in a build of their own that builds only them and the DDS-free
# libraries they load with; each runs for FZM_FUZZ_SECONDS from a corpus of
# the shipped files (ctest label fuzz). A finding leaves crash-*/timeout-*
# in build-fuzz/tests/fuzz/.
if [[ "${FZM_FUZZ:-1}" == 1 ]]; then
  mkdir -p build-fuzz
  progress_run "configure (fuzz)" build-fuzz/configure.log cmake -S . -B build-fuzz \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
    -DFZM_FUZZ=ON -DFZM_BUILD_TESTS=OFF -DFZM_BUILD_BENCHMARKS=OFF -DFZM_FUZZ_SECONDS="${FZM_FUZZ_SECONDS:-10}"
  progress_run "build (fuzz)" build-fuzz/build.log cmake --build build-fuzz -j "$jobs" --target fzm_fuzzers
  (cd build-fuzz && ctest -L fuzz --output-on-failure -j "${FZM_TEST_JOBS:-$jobs}")
fi
