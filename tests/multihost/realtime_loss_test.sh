#!/bin/bash
# Real time at 20 Hz across network namespaces, with and without packet loss
# (issue 17): fzm-sim runs experiment 3 in real time (`--mode realtime`, dt
# 0.05 s: one step every 50 ms of wall clock, never waiting) on one host,
# the planner and the navigator on another, discovery through a Discovery
# Server beside fzm-sim, with the shipped profile
# deploy/profiles/discovery-client.xml (UDP only, no shared memory). Each
# host is a network namespace with a veth into a bridge that lives in a
# namespace of its own, so nothing touches this machine's interfaces.
#
# Two such systems run at the same time, so both see the same machine load:
#   without loss: host a 10.77.0.1 (server, fzm-sim), b 10.77.0.2 (planner,
#                 navigator), DDS domain 0
#   with loss:    host c 10.77.0.3 (server, fzm-sim), d 10.77.0.4 (planner,
#                 navigator), DDS domain 1; hosts c and d drop LOSS of the
#                 packets they send (iptables statistic match; the kernel
#                 here has no netem), so every link of that system is lossy.
#
# fzm-sim's summary counts `steps_answered`: the steps at whose end the
# navigator's command for that step (or a later one) had arrived -- the
# steps answered within their step -- and `first_answered_step`. Each run
# is STEPS steps; the shares are of the steps from the first answered one
# (before it the navigator is still starting: in real time fzm-sim does not
# wait for its first answer, and a lost discovery packet can delay that by
# a second), and that first step must come in the first half of the run.
#
# Pass rule (counts of steps, not wall time):
#   - the lossy system answers at least TARGET (default 0.99) of its steps
#     within their step; OR, on a machine too loaded to hold 20 Hz even
#     without loss (the lossless system below TARGET too), the loss costs
#     at most 1 % of the steps: (missed with loss) - (missed without) <=
#     STEPS / 100. The second clause keeps the test from failing for the
#     machine's load rather than for the network; the output says which
#     clause passed, with both shares.
#   - the lossless system answers at least half of its steps (else the
#     comparison means nothing: the navigator is not keeping up at all).
# Exit 77 (skipped, with the reason) when network namespaces cannot be made.
#
# Usage: realtime_loss_test.sh BIN_DIR SOURCE_DIR [LOSS=0.05] [STEPS=400] [TARGET=0.99]
# KEEP=1 keeps the logs; PROFILE=FILE replaces the profile.
set -u
BIN=$1
SRC=$2
LOSS=${3:-0.05}
STEPS=${4:-400}
TARGET=${5:-0.99}
SCENARIO=$SRC/scenarios/office/exp3.yaml
PROFILE=${PROFILE:-$SRC/deploy/profiles/discovery-client.xml}

skip() { echo "SKIP: $*"; exit 77; }
fail() { echo "FAIL: $*"; exit 1; }
[ "$(id -u)" = 0 ] || skip "network namespaces need root"
command -v ip >/dev/null || skip "no ip(8) (iproute2)"
command -v fastdds >/dev/null || skip "no fastdds tool (fastdds-tools)"
command -v iptables >/dev/null || skip "no iptables for the packet loss"

# shellcheck source=tests/multihost/netns.sh
. "$SRC/tests/multihost/netns.sh"
P="fzmrt$$"  # namespace names: unique per run, so runs never collide
T=$(mktemp -d /tmp/fzm-realtime-XXXXXX)
PIDS=()
cleanup() {
  for pid in "${PIDS[@]}"; do kill -TERM -- "-$pid" 2>/dev/null; done
  sleep 0.5
  for pid in "${PIDS[@]}"; do kill -KILL -- "-$pid" 2>/dev/null; done
  netns_delete "$P" a b c d
  wait 2>/dev/null
  if [ "${KEEP:-0}" = 1 ]; then echo "logs kept in $T"; else rm -rf "$T"; fi
}
trap cleanup EXIT

netns_bridge "$P" a b c d || skip "cannot create a network namespace"  # a-d: 10.77.0.1-4
for h in c d; do
  # The first rule only counts what is sent; the second drops LOSS of it.
  ip netns exec "$P-$h" iptables -A OUTPUT -o eth0 || skip "iptables does not work in a namespace here"
  ip netns exec "$P-$h" iptables -A OUTPUT -o eth0 -m statistic --mode random --probability "$LOSS" -j DROP ||
    skip "iptables cannot drop packets in a namespace here"
done

# Runs "$@" on host $1 in its own process group (setsid), output to $T/$2.log;
# hosts a and b are the lossless system (domain 0, server on a), c and d
# the lossy one (domain 1, server on c).
env_of() {
  case $1 in
    a) echo FZM_DOMAIN=0 FZM_DDS_ADDRESS=10.77.0.1 FZM_DISCOVERY_SERVER=10.77.0.1 ;;
    b) echo FZM_DOMAIN=0 FZM_DDS_ADDRESS=10.77.0.2 FZM_DISCOVERY_SERVER=10.77.0.1 ;;
    c) echo FZM_DOMAIN=1 FZM_DDS_ADDRESS=10.77.0.3 FZM_DISCOVERY_SERVER=10.77.0.3 ;;
    d) echo FZM_DOMAIN=1 FZM_DDS_ADDRESS=10.77.0.4 FZM_DISCOVERY_SERVER=10.77.0.3 ;;
  esac
}
on() {
  local host=$1 name=$2
  shift 2
  # shellcheck disable=SC2046 # env_of: words VAR=VALUE
  setsid ip netns exec "$P-$host" env $(env_of "$host") "$@" >"$T/$name.log" 2>&1 &
  PIDS+=($!)
}
in_ns() {
  local host=$1
  shift
  # shellcheck disable=SC2046
  ip netns exec "$P-$host" env $(env_of "$host") "$@"
}
field() { sed -n "s/.*$1\":\([0-9.]*\).*/\1/p" "$2"; }

# One system: $1 label, $2 the host of the server and fzm-sim, $3 the host
# of the planner and the navigator, $4 the server's address.
start() {
  local label=$1 sim=$2 nav=$3 server=$4
  on "$sim" "discovery-$label" fastdds discovery -i 0 -l "$server" -p 11811
  on "$nav" "planner-$label" "$BIN/fzm-planner" --profile "$PROFILE" --map "$SRC/scenarios/office/map.yaml" \
    --exit-on-clock-end
  on "$nav" "navigator-$label" "$BIN/fzm-navigator" --profile "$PROFILE" --escape off --exit-on-clock-end
}
# Its run, in the background: fzm-sim's exit status in $T/status-$1.
drive() {
  local label=$1 sim=$2 status
  # Both heard through the server before the clock starts (in real time
  # fzm-sim does not wait for its controllers).
  local heard=""
  for _ in $(seq 1 20); do
    in_ns "$sim" timeout 20 "$BIN/fzm" status --profile "$PROFILE" --duration 1.5 >"$T/heard-$label.out" 2>&1
    if grep -q fzm-planner "$T/heard-$label.out" && grep -q fzm-navigator "$T/heard-$label.out"; then
      heard=yes
      break
    fi
  done
  if [ -z "$heard" ]; then
    echo "not heard" >"$T/status-$label"
    return
  fi
  # --min-subscribers 2: the planner's and the navigator's readers of the
  # robot's state matched before step 0.
  in_ns "$sim" timeout $((STEPS / 10 + 60)) "$BIN/fzm-sim" --profile "$PROFILE" --scenario "$SCENARIO" \
    --mode realtime --step-limit "$STEPS" --min-subscribers 2 --summary "$T/summary-$label.json" \
    >"$T/sim-$label.log" 2>&1
  status=$?
  echo "$status" >"$T/status-$label"
}

echo "hosts c and d drop $LOSS of the packets they send; two systems of $STEPS real-time steps at once"
start lossless a b 10.77.0.1
start lossy c d 10.77.0.3
drive lossless a &
first=$!
drive lossy c &
second=$!
wait "$first" "$second"
for label in lossless lossy; do
  status=$(cat "$T/status-$label" 2>/dev/null)
  [ "$status" != "not heard" ] || fail "$label: fzm status did not hear the planner and the navigator (logs: KEEP=1)"
  # 3: the step limit (the goal needs ~1230 steps), 0: goals met.
  [ "$status" = 0 ] || [ "$status" = 3 ] || fail "$label: fzm-sim exited $status: $(tail -3 "$T/sim-$label.log")"
  [ -s "$T/summary-$label.json" ] || fail "$label: no summary"
  grep -q '"collisions":0' "$T/summary-$label.json" || fail "$label: collisions"
done

for h in c d; do
  ip netns exec "$P-$h" iptables -L OUTPUT -v -x -n | awk -v h="$h" 'NR == 3 {sent = $1} NR == 4 {printf "host %s dropped %d of the %d packets it sent\n", h, $1, sent}'
done
steps0=$(field '"steps' "$T/summary-lossless.json")
ans0=$(field steps_answered "$T/summary-lossless.json")
first0=$(field first_answered_step "$T/summary-lossless.json")
steps1=$(field '"steps' "$T/summary-lossy.json")
ans1=$(field steps_answered "$T/summary-lossy.json")
first1=$(field first_answered_step "$T/summary-lossy.json")
[ -n "$ans0" ] && [ -n "$ans1" ] && [ -n "$first0" ] && [ -n "$first1" ] || fail "the summaries have no steps_answered"
[ "$steps0" = "$STEPS" ] && [ "$steps1" = "$STEPS" ] || fail "runs of $steps0 and $steps1 steps, not $STEPS"
awk -v s="$STEPS" -v a0="$ans0" -v f0="$first0" -v a1="$ans1" -v f1="$first1" -v loss="$LOSS" -v target="$TARGET" 'BEGIN {
  # Counted from the first step the navigator answered: before it, it was
  # still starting (its first samples, the robot description), which real
  # time does not wait for and which is not what the target is about.
  n0 = s - f0; n1 = s - f1
  printf "first step answered: step %d without loss, step %d with loss\n", f0, f1
  printf "steps answered within their step (20 Hz, real time) from the first: without loss %d of %d (%.2f %%), with %s loss %d of %d (%.2f %%)\n",
    a0, n0, 100 * a0 / n0, loss, a1, n1, 100 * a1 / n1
  if (n0 < s / 2 || n1 < s / 2) { print "FAIL: the navigator did not answer within the first half of a run"; exit 1 }
  if (a0 < n0 / 2) { print "FAIL: even without loss fewer than half of the steps were answered in time"; exit 1 }
  if (a1 >= target * n1) { printf "PASS: with loss >= %.0f %% of the steps answered within their step\n", 100 * target; exit 0 }
  if (a0 < target * n0 && (n1 - a1) / n1 - (n0 - a0) / n0 <= 0.01) {
    printf "PASS (loaded machine): below %.0f %% even without loss; the loss costs %.2f %% of the steps (<= 1 %%)\n",
      100 * target, 100 * ((n1 - a1) / n1 - (n0 - a0) / n0)
    exit 0
  }
  printf "FAIL: with loss %.2f %% of the steps answered within their step (< %.0f %%), without %.2f %%\n",
    100 * a1 / n1, 100 * target, 100 * a0 / n0
  exit 1
}'
