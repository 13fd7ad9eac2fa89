#!/usr/bin/env bash
# Installs every Debian package fuzzymotion needs to build, test and benchmark.
# Idempotent: packages that `dpkg -s` already reports installed are skipped, and
# `apt-get update` runs only when something is missing, so a second run takes
# about a second.
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake pkg-config git clang-format
  # the fuzz targets (tests/fuzz): clang's libFuzzer, ASan and UBSan runtimes
  clang-14 libclang-rt-14-dev
  # the no-leak test captures on the non-loopback interfaces; the multi-host
  # tests make network namespaces (ip) and drop packets in them (iptables)
  tcpdump iproute2 iptables
  # DDS Security: `fzm security` makes and checks the CA, identities and
  # signed documents with the openssl tool
  openssl
  # DDS: Fast DDS 2.9, its IDL generator and the `fastdds` tool
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  # a second DDS implementation (examples/cyclone_navigator): Cyclone DDS 0.10
  # (library and CMake package) and its IDL compiler idlc
  cyclonedds-dev cyclonedds-tools
  # geometry and world model
  libeigen3-dev libfcl-dev liboctomap-dev
  # configuration, logging, command line, storage, figures, fuzzy Function terms
  libyaml-cpp-dev libspdlog-dev libfmt-dev libcli11-dev libsqlite3-dev libcairo2-dev libmuparser-dev
  # fzm-foxglove's WebSocket server: Boost.Beast and Boost.Asio (header-only)
  libboost-dev
  # tests and benchmarks (fuzzylite and Boost.Graph are oracles/peers only)
  libgtest-dev libgmock-dev libbenchmark-dev libfuzzylite-dev libboost-graph-dev
  # fuzzylite's example engines (/usr/share/doc/fuzzylite/examples), oracle tests
  fuzzylite
  # MCAP round-trip test runs the official TypeScript readers under Node
  nodejs
  # fzm-foxglove's page is tested in a real browser, headless (puppeteer-core)
  chromium
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg -s "$p" >/dev/null 2>&1; then
    missing+=("$p")
  fi
done

# The machine's Node.js build bundles npm (and conflicts with Debian's npm
# package); ask for Debian's only where no npm is on the PATH.
command -v npm >/dev/null 2>&1 || missing+=(npm)

if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  if [[ $(id -u) -ne 0 ]]; then
    SUDO=sudo
  else
    SUDO=
  fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all ${#PACKAGES[@]} Debian packages present"
fi

# ---------------------------------------------------------------- npm (tests)
# Two tests run official TypeScript packages under Node: the MCAP read-back
# test (tests/logger/mcap: @mcap/core, @foxglove/omgidl-serialization) and
# fzm-foxglove's system test (tests/foxglove: Foxglove's own client
# @foxglove/ws-protocol over ws, its decoders and schemas). Install each from
# its committed lock file into its node_modules (tests/foxglove also holds
# puppeteer-core, which drives Debian's chromium for the page test); this also fills npm's cache,
# so the tests' own `npm ci` in the build tree works offline. Skipped when
# already installed.
repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# npm_ci DIR PACKAGE WHAT: `npm ci` in DIR unless PACKAGE is installed there.
npm_ci() {
  local dir="$repo_root/$1"
  if [[ -f "$dir/package-lock.json" && ! -d "$dir/node_modules/$2" ]]; then
    echo "setup: npm ci in $1 ($3)"
    (cd "$dir" && npm ci --no-audit --no-fund)
  else
    echo "setup: $3's npm packages present"
  fi
}
npm_ci tests/logger/mcap @mcap/core "MCAP read-back test"
npm_ci tests/foxglove puppeteer-core "Foxglove bridge and page tests"
