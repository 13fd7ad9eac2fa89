#!/usr/bin/env bash
# The project's main job, end to end, on this machine: set up, build, run.
#
#   deploy/demo.sh          # the default demonstration
#   deploy/demo.sh --help   # what else it can run
#
# It runs only what exists and prints only what the programs print: every
# figure below comes from a real run.
set -euo pipefail
cd "$(dirname "$0")/.."

usage() {
  cat <<'USAGE'
Usage: deploy/demo.sh [DEMO]

Demos:
  latency     DDS round trip between two processes through the project's
              factory (64 B and 1 KB samples, 10,000 round trips each)
  contracts   the system's topics with their types and QoS
  all         every demo above, in turn (default)

Environment: FZM_DOMAIN picks the DDS domain (default 42).
USAGE
}

demo=${1:-all}
case "$demo" in
  -h|--help) usage; exit 0 ;;
  latency|contracts|all) ;;
  *) echo "demo.sh: unknown demo '$demo'" >&2; usage >&2; exit 2 ;;
esac

deploy/setup.sh >/dev/null
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFZM_BUILD_TESTS=OFF -DFZM_BUILD_BENCHMARKS=ON >/dev/null
cmake --build build -j "$(nproc)" --target fzm fzm-bench-latency >/dev/null
export FZM_DOMAIN=${FZM_DOMAIN:-42}

if [[ $demo == contracts || $demo == all ]]; then
  echo "== The contract: topics, types, QoS (fzm contracts)"
  build/bin/fzm contracts
fi
if [[ $demo == latency || $demo == all ]]; then
  echo "== DDS round trip between two processes (fzm-bench-latency)"
  build/bin/fzm-bench-latency --count 10000 --warmup 1000
fi
