#!/usr/bin/env bash
# The project's test command (CI runs exactly this through .ci/run):
# install what is missing, configure, build, run the whole test suite.
#
#   deploy/test.sh                 # Release-with-debug-info build in build/
#   FZM_SANITIZE=1 deploy/test.sh  # ASan+UBSan build in build-asan/
#   FZM_TEST_JOBS=4 deploy/test.sh # ctest parallelism (default: nproc)
#
# Exits non-zero on any failure. Also removes stale Fast DDS shared-memory
# segments a crashed earlier run may have left in /dev/shm.
set -euo pipefail
cd "$(dirname "$0")/.."

deploy/setup.sh

jobs=$(nproc)
build=build
cmake_args=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DFZM_BUILD_TESTS=ON -DFZM_BUILD_BENCHMARKS=ON -DFZM_WERROR=ON)
if [[ "${FZM_SANITIZE:-0}" == 1 ]]; then
  build=build-asan
  cmake_args+=(-DFZM_SANITIZE=ON -DFZM_BUILD_BENCHMARKS=OFF)
  # new_delete_type_mismatch: Debian's libfastrtps 2.9.1 itself deletes its
  # StatisticsReaderImpl through an RTPSReader pointer of another size when a
  # participant is destroyed (inside the library, not in project code).
  export ASAN_OPTIONS=new_delete_type_mismatch=0:abort_on_error=1:detect_leaks=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
fi

cmake -S . -B "$build" "${cmake_args[@]}"
cmake --build "$build" -j "$jobs"

fastdds shm clean >/dev/null 2>&1 || true
cd "$build"
ctest --output-on-failure -j "${FZM_TEST_JOBS:-$jobs}" --timeout 600
