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

# ---------------------------------------------------------------- npm (logger)
# The MCAP read-back test (tests/logger) runs the official TypeScript readers,
# @mcap/core and @foxglove/omgidl-serialization, under Node. Install them from
# the committed lock file into tests/logger/mcap/node_modules; this also fills
# npm's cache, so the test's own `npm ci` in the build tree works offline.
# Skipped when already installed.
repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
mcap_check="$repo_root/tests/logger/mcap"
if [[ -f "$mcap_check/package-lock.json" && ! -d "$mcap_check/node_modules/@mcap/core" ]]; then
  echo "setup: npm ci in tests/logger/mcap (MCAP read-back test)"
  (cd "$mcap_check" && npm ci --no-audit --no-fund)
else
  echo "setup: MCAP read-back test's npm packages present"
fi
# The same for fzm-foxglove's system test (tests/foxglove): Foxglove's own
# client (@foxglove/ws-protocol over ws), decoders and schemas.
foxglove_check="$repo_root/tests/foxglove"
if [[ -f "$foxglove_check/package-lock.json" && ! -d "$foxglove_check/node_modules/@foxglove/ws-protocol" ]]; then
  echo "setup: npm ci in tests/foxglove (Foxglove bridge test)"
  (cd "$foxglove_check" && npm ci --no-audit --no-fund)
else
  echo "setup: Foxglove bridge test's npm packages present"
fi
