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
cmake -S "$src/tests/install/consumer" -B "$tmp/consumer" -DCMAKE_PREFIX_PATH="$tmp/prefix" >/dev/null
cmake --build "$tmp/consumer" -j2 >/dev/null
out=$(FZM_DOMAIN=0 "$tmp/consumer/consumer")
echo "consumer: $out"
[[ "$out" == *"topics; r1 0.25" ]]
