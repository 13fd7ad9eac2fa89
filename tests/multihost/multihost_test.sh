#!/bin/bash
# The office system split across three "hosts" -- Linux network namespaces
# on a bridge that lives in a namespace of its own, so nothing touches this
# machine's interfaces -- with discovery through a Fast DDS Discovery Server
# and the shipped profile deploy/profiles/discovery-client.xml (UDP only, no
# shared memory):
#
#   host a 10.77.0.1: the Discovery Server (fastdds discovery) and fzm-sim
#   host b 10.77.0.2: fzm-planner and fzm-navigator
#   host c 10.77.0.3: fzm-logger, and fzm status
#
# Checks: fzm status on host c hears the heartbeats of every host; experiment
# 3 (scenarios/office/exp3.yaml) arrives without collision with the state
# hash of the single-host lockstep run (exp3.expected.json); the logger on
# host c recorded the run. Exit 77 (skipped, with the reason) when network
# namespaces cannot be made (not root, no ip(8), a container without
# CAP_NET_ADMIN).
#
# With LOSS (a probability, e.g. 0.05), every host drops that share of the
# packets it sends (iptables statistic match; the kernel here has no netem),
# and the run must still give the same hash.
#
# Usage: multihost_test.sh BIN_DIR SOURCE_DIR [LOSS]
set -u
BIN=$1
SRC=$2
LOSS=${3:-0}
SCENARIO=$SRC/scenarios/office/exp3.yaml
PROFILE=$SRC/deploy/profiles/discovery-client.xml
EXPECTED=$(sed -n 's/.*"state_hash": *"\([0-9a-f]*\)".*/\1/p' "$SRC/scenarios/office/exp3.expected.json")

skip() { echo "SKIP: $*"; exit 77; }
fail() { echo "FAIL: $*"; exit 1; }
[ "$(id -u)" = 0 ] || skip "network namespaces need root"
command -v ip >/dev/null || skip "no ip(8) (iproute2)"
command -v fastdds >/dev/null || skip "no fastdds tool (fastdds-tools)"

P="fzmmh$$"  # namespace names: unique per run, so runs never collide
T=$(mktemp -d /tmp/fzm-multihost-XXXXXX)
PIDS=()
cleanup() {
  for pid in "${PIDS[@]}"; do kill -TERM -- "-$pid" 2>/dev/null; done
  sleep 0.5
  for pid in "${PIDS[@]}"; do kill -KILL -- "-$pid" 2>/dev/null; done
  wait 2>/dev/null
  for ns in a b c br; do ip netns del "$P-$ns" 2>/dev/null; done
  if [ "${KEEP:-0}" = 1 ]; then echo "logs kept in $T"; else rm -rf "$T"; fi
}
trap cleanup EXIT

ip netns add "$P-br" 2>/dev/null || skip "cannot create a network namespace"
ip -n "$P-br" link set lo up
ip -n "$P-br" link add br0 type bridge
ip -n "$P-br" link set br0 up
n=1
for h in a b c; do
  ip netns add "$P-$h"
  ip -n "$P-br" link add "v$h" type veth peer name eth0 netns "$P-$h"
  ip -n "$P-br" link set "v$h" master br0 up
  ip -n "$P-$h" addr add "10.77.0.$n/24" dev eth0
  ip -n "$P-$h" link set eth0 up
  ip -n "$P-$h" link set lo up
  n=$((n + 1))
done

if [ "$LOSS" != 0 ]; then
  command -v iptables >/dev/null || skip "no iptables for the packet loss"
  for h in a b c; do
    ip netns exec "$P-$h" iptables -A OUTPUT -o eth0 -m statistic --mode random --probability "$LOSS" -j DROP ||
      skip "iptables cannot drop packets in a namespace here"
  done
  echo "every host drops $LOSS of the packets it sends"
fi

# Runs "$@" on host $1 in its own process group (setsid), output to $T/$2.log.
on() {
  local host=$1 name=$2 address
  shift 2
  case $host in a) address=10.77.0.1 ;; b) address=10.77.0.2 ;; c) address=10.77.0.3 ;; esac
  setsid ip netns exec "$P-$host" env FZM_DOMAIN=0 FZM_DDS_ADDRESS=$address \
    FZM_DISCOVERY_SERVER=10.77.0.1 "$@" >"$T/$name.log" 2>&1 &
  PIDS+=($!)
}

on a discovery fastdds discovery -i 0 -l 10.77.0.1 -p 11811
on c logger "$BIN/fzm-logger" --profile "$PROFILE" -o "$T/run.db" --await-heartbeats 3
on b planner "$BIN/fzm-planner" --profile "$PROFILE" --map "$SRC/scenarios/office/map.yaml" --exit-on-clock-end
on b navigator "$BIN/fzm-navigator" --profile "$PROFILE" --escape off --exit-on-clock-end

# Every host's heartbeats, heard on host c through the server.
heard=""
for _ in $(seq 1 20); do
  ip netns exec "$P-c" env FZM_DOMAIN=0 FZM_DDS_ADDRESS=10.77.0.3 FZM_DISCOVERY_SERVER=10.77.0.1 \
    timeout 20 "$BIN/fzm" status --profile "$PROFILE" --duration 1.5 >"$T/status.out" 2>&1
  if grep -q fzm-planner "$T/status.out" && grep -q fzm-navigator "$T/status.out" &&
    grep -q fzm-logger "$T/status.out"; then
    heard=yes
    break
  fi
done
cat "$T/status.out"
[ -n "$heard" ] || fail "fzm status on host c did not hear every host's heartbeat (logs: KEEP=1)"

# The run, on host a; fzm-sim waits for the planner and navigator (the
# scenario's lockstep participants) before step 0.
ip netns exec "$P-a" env FZM_DOMAIN=0 FZM_DDS_ADDRESS=10.77.0.1 FZM_DISCOVERY_SERVER=10.77.0.1 \
  timeout 300 "$BIN/fzm-sim" --profile "$PROFILE" --scenario "$SCENARIO" --summary "$T/summary.json" \
  >"$T/sim.log" 2>&1
status=$?
cat "$T/summary.json" 2>/dev/null; echo
tail -3 "$T/sim.log"
[ "$status" = 0 ] || fail "fzm-sim exited $status (0: goals met)"
grep -q '"collisions":0' "$T/summary.json" || fail "collisions in the multi-host run"
grep -q '"lockstep_timeouts":0' "$T/summary.json" || fail "lockstep timeouts in the multi-host run"
grep -q "\"state_hash\":\"$EXPECTED\"" "$T/summary.json" ||
  fail "state hash differs from the single-host run's $EXPECTED"

# The logger on host c recorded the run: stop it, read the file.
kill -TERM -- "-${PIDS[1]}" 2>/dev/null
for _ in $(seq 1 50); do kill -0 "${PIDS[1]}" 2>/dev/null || break; sleep 0.1; done
"$BIN/fzm" log info "$T/run.db" >"$T/info.out" 2>&1 || fail "fzm log info: $(cat "$T/info.out")"
grep -q "fzm/mobile/state" "$T/info.out" || fail "the logger on host c recorded no robot state: $(cat "$T/info.out")"
echo "PASS: exp3 across three namespaces through a Discovery Server (loss $LOSS), hash $EXPECTED," \
  "$(sed -n 's/.*"wall_time_s":\([0-9.]*\).*/\1/p' "$T/summary.json") s for 1240 steps"
