#!/usr/bin/env bash
# The project's main job, end to end, on this machine: set up, build, run.
#
#   deploy/demo.sh          # experiment 3 of the chapter's §5.3 (the default)
#   deploy/demo.sh --help   # what else it can run
#
# It runs only what exists and prints only what the programs print: every
# figure below comes from a real run.
set -euo pipefail
cd "$(dirname "$0")/.."

usage() {
  cat <<'USAGE'
Usage: deploy/demo.sh [DEMO]

Missions on the office world of the chapter's Fig. 7 (fzm-sim in lockstep,
fzm-navigator, fzm-planner, fzm-logger; deploy/office.yaml):
  exp3        R1 -> the bookcase in R4 through D1, J1, C2 and D7 (default)
  exp1        corridor C1 -> the desk in R2 through J1, C2 and D4
  exp2        room R1 -> a position in corridor C1 through D1 and J1
  exp4        experiment 3 with an unexpected box in R4 on the robot's way
  d7_closed   experiment 3, but D7 closes while the robot is on its way:
              the planner replans through D5, R3 and D6
  missions    all five above, in turn

Other demos:
  latency     DDS round trip between two processes through the project's
              factory (64 B and 1 KB samples, 10,000 round trips each)
  contracts   the system's topics with their types and QoS
  all         contracts, latency and every mission

Each mission prints its plan, its progress step by step and the result,
and writes the run's record (SQLite, fzm log info FILE) and a figure (the
map, the route, the path driven, like Fig. 10) to $FZM_DEMO_OUT (default
/tmp/fzm-demo). FZM_DOMAIN picks the DDS domain (default 42).
USAGE
}

missions=(exp3 exp1 exp2 exp4 d7_closed)
demo=${1:-exp3}
case "$demo" in
  -h|--help) usage; exit 0 ;;
  exp1|exp2|exp3|exp4|d7_closed|missions|latency|contracts|all) ;;
  *) echo "demo.sh: unknown demo '$demo'" >&2; usage >&2; exit 2 ;;
esac

source deploy/progress.sh
mkdir -p build
progress_run setup build/setup.log deploy/setup.sh
progress_run configure build/configure.log \
  cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFZM_BUILD_TESTS=OFF -DFZM_BUILD_BENCHMARKS=ON
targets=(fzm)
case "$demo" in
  latency|all) targets+=(fzm-bench-latency) ;;
esac
case "$demo" in
  latency|contracts) ;;
  *) targets+=(fzm-sim fzm-navigator fzm-planner fzm-logger fzm-mission-watch) ;;
esac
progress_run build build/build.log cmake --build build -j "$(nproc)" --target "${targets[@]}"
export FZM_DOMAIN=${FZM_DOMAIN:-42}
out=${FZM_DEMO_OUT:-/tmp/fzm-demo}

describe() {
  case "$1" in
    exp1) echo "Experiment 1 (§5.3): robot r1 in corridor C1 is sent to the desk in R2" ;;
    exp2) echo "Experiment 2 (§5.3): robot r1 in room R1 is sent to a position in corridor C1" ;;
    exp3) echo "Experiment 3 (§5.3): robot r1 in room R1 is sent to the bookcase in R4" ;;
    exp4) echo "Experiment 4 (§5.3): experiment 3 with an unexpected obstacle in R4" ;;
    d7_closed) echo "Replanning: experiment 3, door D7 closes at 40 s while the robot is on its way" ;;
  esac
}

# One mission through the deployment file: the watcher's lines are the plan
# and the progress, the simulator's last line the result.
mission() {
  local name=$1
  mkdir -p "$out"
  rm -f "$out/$name.db" "$out/$name.png" "$out/$name.csv" "$out/$name-summary.json"
  echo "== $(describe "$name")"
  local code=0
  FZM_SCENARIO="scenarios/office/$name.yaml" FZM_RECORD="$out/$name.db" FZM_FIGURE="$out/$name.png" \
  FZM_PATH_CSV="$out/$name.csv" FZM_SUMMARY="$out/$name-summary.json" \
  FZM_TITLE="fuzzymotion: $(describe "$name")" \
    build/bin/fzm launch deploy/office.yaml 2>&1 |
    sed -n -e 's/^\[watch\] //p' -e 's/^\[sim\] .*\] run ended: /result: /p' || code=$?
  echo "record: $out/$name.db   summary: $out/$name-summary.json"
  return "$code"
}

if [[ $demo == contracts || $demo == all ]]; then
  echo "== The contract: topics, types, QoS (fzm contracts)"
  build/bin/fzm contracts
fi
if [[ $demo == latency || $demo == all ]]; then
  echo "== DDS round trip between two processes (fzm-bench-latency)"
  build/bin/fzm-bench-latency --count 10000 --warmup 1000
fi
case "$demo" in
  missions|all) for m in "${missions[@]}"; do mission "$m"; done ;;
  exp1|exp2|exp3|exp4|d7_closed) mission "$demo" ;;
esac
