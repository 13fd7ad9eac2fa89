#!/bin/bash
# Discovery time of the office system (experiment 3's fzm-sim, fzm-planner,
# fzm-navigator and an fzm-logger), in one run, per variant:
#
#   loopback   all four in one namespace, the default profile (loopback UDP
#              and shared memory): the single-host reference
#   multicast  deploy/profiles/lan.xml: fzm-sim on host a, the planner and
#              the navigator on host b, the logger on host c (three network
#              namespaces on a bridge), SPDP multicast on eth0
#   server     deploy/profiles/discovery-client.xml, the same hosts, a Fast
#              DDS Discovery Server on host a (started before the clock)
#   secure     only when SECURE_PROFILE=FILE is set (a deploy/profiles/secure*.xml):
#              that profile, the same hosts; with a Discovery Server when the
#              profile names FZM_DISCOVERY_SERVER (`fastdds discovery`, or the
#              command line in SECURE_SERVER). SECURE_ENV adds VAR=VALUE words
#              to every process's environment (e.g. FZM_SECURITY_DIR=DIR);
#              every process also gets FZM_IDENTITY and FZM_ROLE set to its
#              role (sim, planner, navigator, logger).
#
# What is timed: from starting the four processes together until fzm-sim
# ends step 0 of a lockstep run. fzm-sim starts step 0 only when both ends
# of every match the run needs are made, the way `fzm run --record` makes
# sure of it (docs/logger.md): the logger awaits a writer on each topic for
# each process that writes it (--await-writers, the list `fzm run --record`
# computes) and reports ready, fzm-sim awaits that logger (--await-logger),
# its own writers matched by the logger's readers, and three readers of the
# robot's state (logger, planner, navigator); step 0 then needs the
# planner's and the navigator's answers. The same process start-up (map
# loading, the OctoMap) is in every variant; the loopback row is the
# baseline. Also printed: fzm-sim's own wall time from its run loop's start
# (after its start-up) to the end of step 0.
#
# Needs root (network namespaces); exit 77 when they cannot be made.
# Usage: bench/multihost/discovery_time.sh BIN_DIR SOURCE_DIR [RUNS=5]
set -u
BIN=$1
SRC=$2
RUNS=${3:-5}
SCENARIO=$SRC/scenarios/office/exp3.yaml
MAP=$SRC/scenarios/office/map.yaml
# shellcheck source=netns.sh
. "$(dirname "$0")/netns.sh"
command -v fastdds >/dev/null || { echo "SKIP: no fastdds tool (fastdds-tools)"; exit 77; }
ns_setup a b c
export FZM_DOMAIN=0
VARIANTS=(loopback multicast server)
[ -n "${SECURE_PROFILE:-}" ] && VARIANTS+=(secure)

# The logger's --await-writers for experiment 3: what `fzm run
# scenarios/office/exp3.yaml --record FILE` passes its logger (run_record.cpp:
# the writers of each topic among fzm-sim, fzm-logger, the planner and the
# navigator), read off its command line.
AWAIT=()
for w in fzm/arm/proximity=1 fzm/arm/state=1 fzm/arm/target=1 fzm/logger/status=1 fzm/map/topological=1 \
  fzm/mission/plan=1 fzm/mission/request=1 fzm/mission/status=1 fzm/mission/step_status=1 \
  fzm/mobile/drive_cmd=1 fzm/mobile/scan=1 fzm/mobile/state=1 fzm/nav/local_goal=2 fzm/nav/status=1 \
  fzm/sim/clock=1 fzm/sim/collision=1 fzm/sim/robot_description=1 fzm/sim/step_ack=2 fzm/sim/world=1 \
  fzm/system/safety_event=2; do
  AWAIT+=(--await-writers "$w")
done

now() { date +%s.%N; }
# The time of day of a log line's "[HH:MM:SS.mmm]" as seconds since the epoch.
log_time() { date -d "$(date +%F) $(sed -n "s/^\[\([0-9:.]*\)\].*$1.*/\1/p" "$2" | head -1)" +%s.%N; }

# One run: $1 variant, $2 run number. Prints "variant ready_s sim_wall_s".
run() {
  local v=$1 i=$2 profile="" server="" opt=() ha=a hb=b hc=c
  case $v in
    loopback) hb=a hc=a ;;
    multicast) profile=$SRC/deploy/profiles/lan.xml ;;
    server) profile=$SRC/deploy/profiles/discovery-client.xml server=1 ;;
    secure) profile=$SECURE_PROFILE; grep -q FZM_DISCOVERY_SERVER "$profile" && server=1 ;;
  esac
  [ -n "$profile" ] && opt=(--profile "$profile")
  local extra=${SECURE_ENV:-}
  [ "$v" = secure ] || extra=""
  local pids=()
  if [ -n "$server" ]; then
    local cmd=(fastdds discovery -i 0 -l 10.77.0.1 -p 11811)
    # shellcheck disable=SC2206 # SECURE_SERVER: a command line
    [ "$v" = secure ] && [ -n "${SECURE_SERVER:-}" ] && cmd=(${SECURE_SERVER})
    on a "ds-$v-$i" "${cmd[@]}"
    pids+=("$NS_LAST")
    sleep 0.5
  fi
  local t0
  t0=$(now)
  NS_ENV="$extra FZM_ROLE=logger FZM_IDENTITY=logger" on "$hc" "logger-$v-$i" "$BIN/fzm-logger" "${opt[@]}" -o "$NS_TMP/$v-$i.db" \
    --name fzmbench "${AWAIT[@]}" --await-heartbeats 4
  pids+=("$NS_LAST")
  NS_ENV="$extra FZM_ROLE=planner FZM_IDENTITY=planner" on "$hb" "planner-$v-$i" "$BIN/fzm-planner" "${opt[@]}" --map "$MAP" \
    --exit-on-clock-end
  pids+=("$NS_LAST")
  NS_ENV="$extra FZM_ROLE=navigator FZM_IDENTITY=navigator" on "$hb" "navigator-$v-$i" "$BIN/fzm-navigator" "${opt[@]}" --escape off \
    --exit-on-clock-end
  pids+=("$NS_LAST")
  NS_ENV="$extra FZM_ROLE=sim FZM_IDENTITY=sim" in_ns "$ha" timeout 60 "$BIN/fzm-sim" "${opt[@]}" --scenario "$SCENARIO" \
    --step-limit 1 --await-logger fzmbench --min-subscribers 3 --summary "$NS_TMP/summary-$v-$i.json" \
    >"$NS_TMP/sim-$v-$i.log" 2>&1
  local status=$?
  ns_stop "${pids[@]}"
  if [ "$status" != 3 ]; then
    echo "$v run $i: fzm-sim exited $status (3: the step limit): $(tail -2 "$NS_TMP/sim-$v-$i.log")" >&2
    return
  fi
  local t1 wall
  t1=$(log_time "run ended" "$NS_TMP/sim-$v-$i.log")
  wall=$(sed -n 's/.*"wall_time_s":\([0-9.]*\).*/\1/p' "$NS_TMP/summary-$v-$i.json")
  awk -v v="$v" -v a="$t0" -v b="$t1" -v w="$wall" 'BEGIN {printf "%s %.3f %.3f\n", v, b - a, w}'
}

for i in $(seq 1 "$RUNS"); do
  for v in "${VARIANTS[@]}"; do
    row=$(run "$v" "$i")
    [ -n "$row" ] && echo "$row" | tee -a "$NS_TMP/rows" | sed "s/^/run $i: /"
  done
done

echo
echo "discovery of the office system (exp3: fzm-sim, fzm-planner, fzm-navigator, fzm-logger), $RUNS runs each"
echo
echo "| variant | runs | median s to step 0 | p99 (max) s | median / loopback | fzm-sim's wait, median s |"
echo "|---|---|---|---|---|---|"
base=$(awk '$1 == "loopback" {print $2}' "$NS_TMP/rows" | median)
for v in "${VARIANTS[@]}"; do
  n=$(awk -v v="$v" '$1 == v' "$NS_TMP/rows" | wc -l)
  [ "$n" = 0 ] && { echo "| $v | 0 | failed (KEEP=1 keeps the logs) | | | |"; continue; }
  m=$(awk -v v="$v" '$1 == v {print $2}' "$NS_TMP/rows" | median)
  q=$(awk -v v="$v" '$1 == v {print $2}' "$NS_TMP/rows" | quantile 0.99)
  w=$(awk -v v="$v" '$1 == v {print $3}' "$NS_TMP/rows" | median)
  awk -v v="$v" -v n="$n" -v m="$m" -v q="$q" -v w="$w" -v b="$base" \
    'BEGIN {printf "| %s | %d | %.2f | %.2f | %.2f | %.2f |\n", v, n, m, q, (b > 0) ? m / b : 0, w}'
done
