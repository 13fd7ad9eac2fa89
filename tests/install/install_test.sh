#!/usr/bin/env bash
# `cmake --install` puts binaries, libraries, headers (generated ones too),
# IDL files and a package config where a downstream project finds them.
# Usage: install_test.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$1
build=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
for f in bin/fzm include/fzm/msg/mobile.h include/fzm/msg/mobilePubSubTypes.h include/fzm/dds/participant.hpp \
         share/fuzzymotion/idl/mobile.idl lib/cmake/fuzzymotion/fuzzymotionConfig.cmake; do
  [[ -e "$tmp/prefix/$f" ]] || { echo "install_test: $f not installed"; exit 1; }
done
consumer_args=(-DCMAKE_PREFIX_PATH="$tmp/prefix")
# Libraries of the sanitizer build need the sanitizers' runtime in the program.
if grep -q '^FZM_SANITIZE:BOOL=ON' "$build/CMakeCache.txt"; then
  consumer_args+=(-DCMAKE_CXX_FLAGS=-fsanitize=address,undefined -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined)
  export ASAN_OPTIONS=new_delete_type_mismatch=0${ASAN_OPTIONS:+:$ASAN_OPTIONS}
fi
cmake -S "$src/tests/install/consumer" -B "$tmp/consumer" "${consumer_args[@]}" >/dev/null
cmake --build "$tmp/consumer" -j2 >/dev/null
out=$(FZM_DOMAIN=0 "$tmp/consumer/consumer")
echo "consumer: $out"
[[ "$out" == *"topics; r1 0.25" ]]
