#!/bin/bash
# The office system split across three "hosts" -- Linux network namespaces
# on a bridge that lives in a namespace of its own, so nothing touches this
# machine's interfaces -- from one deployment file,
# deploy/office-multihost.yaml: each host runs its own launcher,
# `fzm launch --host X deploy/office-multihost.yaml`, which starts and
# supervises that host's processes; discovery goes through a Fast DDS
# Discovery Server and its backup (processes of host a's part), with the
# profile deploy/profiles/discovery-client.xml (UDP only, no shared memory):
#
#   host a 10.77.0.1: fastdds discovery -i 0 (port 11811) and -i 1 (port 11812), fzm-sim
#   host b 10.77.0.2: fzm-planner and fzm-navigator
#   host c 10.77.0.3: fzm-logger, and fzm status
#
# Checks: fzm status on host c hears the heartbeats of every host (fzm-sim,
# fzm-planner, fzm-navigator, fzm-logger and the three launchers);
# experiment 3 (scenarios/office/exp3.yaml) arrives without collision with
# the state hash of the single-host lockstep run (exp3.expected.json); the
# logger on host c recorded the run; every launcher ends with the expected
# code (a and b by themselves, c when stopped). Exit 77 (skipped, with the
# reason) when network namespaces cannot be made (not root, no ip(8), a
# container without CAP_NET_ADMIN).
#
# LOSS (a probability, e.g. 0.05): every host drops that share of the
# packets it sends (iptables statistic match; the kernel here has no netem),
# and the run must still give the same hash.
#
# MODE failover: the primary Discovery Server is killed (SIGKILL, its
# launcher told not to restart it) before hosts b and c start, so every
# participant but fzm-sim discovers the others through the backup only;
# nothing may listen on the primary's port afterwards, and the run must give
# the same hash. MODE failover-late: hosts a and b discover each other
# through both servers first; then the primary is killed, and the late
# participants on host c (the logger, awaited by fzm-sim before step 0, and
# fzm status) must discover everyone through the backup alone.
#
# MODE secure: DDS Security on every fzm process (deploy/profiles/secure.xml,
# identities and signed permissions from `fzm security init`, each process
# its own identity; the launchers and fzm status the tools' one). The secure
# profile discovers by multicast on the bridge: Fast DDS 2.9.1 cannot secure
# a Discovery Server (docs/deploy.md), so the servers run and carry nothing.
#
# In modes plain and secure, tcpdump captures everything on the bridge; the
# capture is then searched for strings every run sends -- the goal place
# ("bookcase", in the mission and its plan), the robot state's type name,
# the logger's label. In the plain run
# each must be there (so the search can find them); in the secure run none
# may be, in several thousand RTPS packets.
#
# Usage: multihost_test.sh BIN_DIR SOURCE_DIR [LOSS [MODE]]   (KEEP=1 keeps the logs)
set -u
BIN=$(cd "$1" && pwd)
SRC=$(cd "$2" && pwd)
LOSS=${3:-0}
MODE=${4:-plain}
DEPLOYMENT=$SRC/deploy/office-multihost.yaml
# The Fast DDS profile of every fzm process and of fzm status (the file
# takes it from FZM_DDS_PROFILE, see host_env).
PROFILE=${MULTIHOST_PROFILE:-$SRC/deploy/profiles/discovery-client.xml}
[ "$MODE" = secure ] && PROFILE=$SRC/deploy/profiles/secure.xml
EXPECTED=$(sed -n 's/.*"state_hash": *"\([0-9a-f]*\)".*/\1/p' "$SRC/scenarios/office/exp3.expected.json")
LIMIT_S=240  # every launcher and fzm status end by then at the latest (timeout(1))

skip() { echo "SKIP: $*"; exit 77; }
fail() {
  echo "FAIL: $*"
  for f in "$T"/*.log; do echo "== $f (last lines)"; tail -15 "$f"; done
  exit 1
}

# Secured, Debian's Fast DDS 2.9.1 now and then leaves one pair of
# participants unmatched for good when several handshakes complete at once
# on a loaded machine (docs/deploy.md, "A pair that never matches"). Such a
# run is no verdict on the system, so it is made again, at most three runs
# in all, each retry said in the output; any other failure fails at once.
# The defect is recognised by what the processes report: fzm-sim's
# controllers never matching it before step 0 (end reason
# controllers_silent), or fzm-planner waiting on an input whose reader
# matches no writer.
if [ "$MODE" = secure ] && [ -z "${MULTIHOST_ATTEMPT:-}" ]; then
  for attempt in 1 2 3; do
    MULTIHOST_ATTEMPT=$attempt "$0" "$@"
    code=$?
    [ "$code" = 75 ] || exit "$code"
    echo "RETRY: run $attempt: a pair of secured participants never matched (Fast DDS 2.9.1)"
  done
  exit 1
fi
unmatched() {
  [ "${MULTIHOST_ATTEMPT:-3}" -lt 3 ] || fail "$* (in the third run as well)"
  echo "UNMATCHED: $*"
  for f in "$T"/launch-*.log; do echo "== $f (last lines)"; tail -8 "$f"; done
  exit 75
}
[ "$(id -u)" = 0 ] || skip "network namespaces need root"
command -v ip >/dev/null || skip "no ip(8) (iproute2)"
command -v fastdds >/dev/null || skip "no fastdds tool (fastdds-tools)"
case $MODE in plain | failover | failover-late | secure) ;; *)
  echo "unknown mode '$MODE' (plain, failover, failover-late, secure)"
  exit 2
  ;;
esac
CAPTURE=""
case $MODE in plain | secure)
  command -v tcpdump >/dev/null || skip "no tcpdump for the capture on the bridge"
  CAPTURE=yes
  ;;
esac
[ "${MULTIHOST_CAPTURE:-1}" = 0 ] && CAPTURE=""  # timing runs (bench/multihost)

# shellcheck source=tests/multihost/netns.sh
. "$SRC/tests/multihost/netns.sh"
P="fzmmh$$"  # namespace names: unique per run, so runs never collide
T=$(mktemp -d /tmp/fzm-multihost-XXXXXX)
declare -A ADDRESS=([a]=10.77.0.1 [b]=10.77.0.2 [c]=10.77.0.3)
SERVER=10.77.0.1

# The environment of every process on host $1, in one place: the launcher
# passes it on to its processes, and deploy/office-multihost.yaml takes its
# addresses, profile (FZM_DDS_PROFILE) and files from it. A secured run
# sets MULTIHOST_PROFILE and adds its variables here (or in EXTRA_ENV).
host_env() {
  local host=$1
  # shellcheck disable=SC2086 # EXTRA_ENV: NAME=value words
  echo FZM_DOMAIN=0 FZM_DDS_PROFILE="$PROFILE" FZM_DDS_ADDRESS="${ADDRESS[$host]}" FZM_DISCOVERY_SERVER=$SERVER \
    FZM_SUMMARY="$T/summary.json" FZM_RECORD="$T/run.db" FZM_LOG_STYLE=plain \
    FZM_PLANNER_LOG=info FZM_NAVIGATOR_LOG=info FZM_LOGGER_LOG=info ${EXTRA_ENV:-}
  # Secured, every new participant makes a PKI-DH handshake with every
  # other: on a loaded 2-core machine the system took over 20 s (fzm-sim's
  # default wait for its controllers) to match once (a fresh-clone suite).
  # 60 s: a pair that has not matched by then never does (see unmatched).
  [ "$MODE" = secure ] && echo FZM_SECURITY_DIR="$T/security" FZM_IDENTITY=fzm-tools FZM_SIM_STARTUP_TIMEOUT=60
  case $MODE in failover*) echo FZM_DISCOVERY_RESTART=never ;; esac
}

declare -A PID  # name -> pid of the process group started by on()
cleanup() {
  # The launchers stop their processes (SIGTERM, then SIGKILL after the
  # grace); whatever is left in the namespaces after that is killed by id.
  for pid in "${PID[@]}"; do kill -TERM -- "-$pid" 2>/dev/null; done
  for _ in $(seq 1 50); do
    alive=""
    for pid in "${PID[@]}"; do kill -0 "$pid" 2>/dev/null && alive=yes; done
    [ -z "$alive" ] && break
    sleep 0.1
  done
  for pid in "${PID[@]}"; do kill -KILL -- "-$pid" 2>/dev/null; done
  netns_delete "$P" a b c
  wait 2>/dev/null
  # A killed Discovery Server (it uses Fast DDS's default transports) leaves
  # its shared-memory segments; this removes only segments nobody holds.
  fastdds shm clean >/dev/null 2>&1
  if [ "${KEEP:-0}" = 1 ]; then echo "logs kept in $T"; else rm -rf "$T"; fi
}
trap cleanup EXIT
trap "exit 1" INT TERM  # the EXIT trap cleans up then too

netns_bridge "$P" a b c || skip "cannot create a network namespace"  # a, b, c: 10.77.0.1-3

if [ "$LOSS" != 0 ]; then
  command -v iptables >/dev/null || skip "no iptables for the packet loss"
  for h in a b c; do
    ip netns exec "$P-$h" iptables -A OUTPUT -o eth0 -m statistic --mode random --probability "$LOSS" -j DROP ||
      skip "iptables cannot drop packets in a namespace here"
  done
  echo "every host drops $LOSS of the packets it sends"
fi

# Runs "$@" on host $1 in a process group of its own (setsid), with the
# host's environment, ended by timeout(1) after LIMIT_S at the latest;
# output to $T/$2.log.
on() {
  local host=$1 name=$2
  shift 2
  # shellcheck disable=SC2046 # host_env's words are NAME=value pairs
  setsid ip netns exec "$P-$host" env $(host_env "$host") timeout "$LIMIT_S" "$@" >"$T/$name.log" 2>&1 &
  PID[$name]=$!
}
launch() { on "$1" "launch-$1" "$BIN/fzm" launch --host "$1" "$DEPLOYMENT"; }

# Waits up to $2 s for the process group started as $1 to end; its exit code in $CODE.
# Secured, a planner stuck on an input no writer of which it matches ends the wait.
CODE=""
await() {
  local name=$1 limit=$2 pid=${PID[$1]}
  for _ in $(seq 1 $((limit * 10))); do
    kill -0 "$pid" 2>/dev/null || break
    if [ "$MODE" = secure ] && [ -f "$T/launch-b.log" ] &&
      grep -q "still waiting after .*this reader matches 0 writer" "$T/launch-b.log"; then
      unmatched "$(grep -m1 "still waiting after" "$T/launch-b.log")"
    fi
    sleep 0.1
  done
  kill -0 "$pid" 2>/dev/null && fail "$name did not end within $limit s"
  wait "$pid"
  CODE=$?
}

if [ "$MODE" = secure ]; then
  # One CA, one identity per process (the deployment file names them), the
  # governance and every permissions document signed; checked before use.
  "$BIN/fzm" security init "$T/security" --days 1 >"$T/security.log" 2>&1 ||
    fail "fzm security init: $(cat "$T/security.log")"
  "$BIN/fzm" security check "$T/security" >>"$T/security.log" 2>&1 ||
    fail "fzm security check: $(cat "$T/security.log")"
fi
if [ -n "$CAPTURE" ]; then
  # Everything that crosses the bridge, whole packets, from before the
  # first process starts.
  setsid ip netns exec "$P-br" timeout "$LIMIT_S" tcpdump -i br0 -s 0 -U -w "$T/bridge.pcap" \
    >"$T/tcpdump.log" 2>&1 &
  PID[tcpdump]=$!
  for _ in $(seq 1 50); do grep -q "listening on" "$T/tcpdump.log" && break; sleep 0.1; done
  grep -q "listening on" "$T/tcpdump.log" || fail "tcpdump did not start on the bridge: $(cat "$T/tcpdump.log")"
fi

# The launchers' plan, checked on host a before anything runs.
# shellcheck disable=SC2046
ip netns exec "$P-a" env $(host_env a) "$BIN/fzm" launch --check --host a "$DEPLOYMENT" >"$T/check.out" 2>&1 ||
  fail "fzm launch --check --host a: $(cat "$T/check.out")"
grep -q "3 processes on host a (of 6 processes)" "$T/check.out" || fail "the plan of host a: $(cat "$T/check.out")"

# Kills the primary Discovery Server (SIGKILL; host a's launcher was told
# not to restart it) once it listens, and checks that nothing listens on
# its port any more. Host a's launcher names its pid; the primary is its
# child running `fastdds discovery -i 0`, leading a process group of its own
# (the Python tool and the fast-discovery-server it starts).
kill_primary() {
  local primary="" launcher
  for _ in $(seq 1 100); do
    launcher=$(sed -n 's/.*(launcher pid \([0-9]*\)).*/\1/p' "$T/launch-a.log")
    [ -n "$launcher" ] && primary=$(ps -o pid=,args= --ppid "$launcher" | awk '/discovery -i 0 /{print $1}')
    [ -n "$primary" ] && ip netns exec "$P-a" ss -lun | grep -q ":11811 " && break
    primary=""
    sleep 0.1
  done
  [ -n "$primary" ] || fail "the primary Discovery Server did not start on host a"
  kill -KILL -- "-$primary"
  for _ in $(seq 1 50); do ip netns exec "$P-a" ss -lun | grep -q ":11811 " || break; sleep 0.1; done
  ip netns exec "$P-a" ss -lun | grep -q ":11811 " && fail "the killed primary still listens on 11811"
  echo "primary Discovery Server (process group $primary) killed"
}
# fzm status on host c, again and again (1.5 s windows, every table
# appended to status.log) until stopped after the run: a process counts as
# heard when any window heard it. (One 15 s window instead missed the
# planner's and the navigator's heartbeats once in six failover runs, while
# it heard host b's launcher throughout; see docs/deploy.md.)
# Secured, 5 s windows: each new fzm status is one more handshake with
# every participant.
status_c() {
  local window=1.5
  [ "$MODE" = secure ] && window=5
  on c status bash -c "while :; do '$BIN/fzm' status --profile '$PROFILE' \
    --duration $window; done"
}

case $MODE in
  plain | secure)
    # fzm status on host c listens from before the first process until
    # after the run, so it hears every heartbeat, host a's fzm-sim included.
    # Hosts c and b first, host a (the servers, fzm-sim) once their
    # processes are ready: fzm-sim's wall time then holds discovery and the
    # ~1230 steps, not the others' start-up (bench/multihost/loss_ratio.sh
    # compares it with and without loss).
    status_c
    launch c
    launch b
    for _ in $(seq 1 300); do
      [ "$(grep -c '^\[\(planner\|navigator\)\] .*ready on domain' "$T/launch-b.log")" = 2 ] &&
        grep -q '^\[logger\] .*ready on domain' "$T/launch-c.log" && break
      sleep 0.1
    done
    launch a
    ;;
  failover)
    # b and c start with the backup only.
    status_c
    launch a
    kill_primary
    launch c
    launch b
    ;;
  failover-late)
    # Hosts a and b discover each other through both servers (fzm status
    # on host b hears fzm-sim, fzm-planner and fzm-navigator); then the
    # primary dies, and the late participants -- the logger (for which
    # fzm-sim waits before step 0: --min-subscribers 3) and fzm status on
    # host c -- find everyone through the backup alone.
    launch a
    launch b
    # Fresh 2 s windows, within fzm-sim's 20 s startup timeout (the late
    # logger must still come in time).
    heard=""
    for _ in $(seq 1 6); do
      # shellcheck disable=SC2046
      # --endpoints: fzm status a SUPER_CLIENT of the servers, so it sees
      # fzm-sim's drive-command reader matched with the navigator (as a
      # plain CLIENT it would see only the heartbeat writers).
      ip netns exec "$P-b" env $(host_env b) timeout 20 "$BIN/fzm" status \
        --profile "$PROFILE" --duration 2 --endpoints >"$T/status-b.out" 2>&1
      grep -q "^fzm-sim " "$T/status-b.out" && grep -q "^fzm-planner " "$T/status-b.out" &&
        grep -q "^fzm-navigator " "$T/status-b.out" &&
        grep -q "reader fzm/mobile/drive_cmd \[fzm::msg::DriveCommand\]: matches fzm-navigator" \
          "$T/status-b.out" && heard=yes && break
    done
    [ -n "$heard" ] || fail "hosts a and b did not discover each other: $(cat "$T/status-b.out")"
    kill_primary
    status_c
    launch c
    ;;
esac

# Host a's launcher ends when fzm-sim does (its one required process): 0
# when the mission arrived; 3 in failover mode (the optional primary server
# failed for good, as it was told).
await launch-a "$LIMIT_S"
code_a=$CODE
cat "$T/summary.json" 2>/dev/null; echo
grep -F "[sim]" "$T/launch-a.log" | tail -3
[ "$MODE" = secure ] && grep -q '"end_reason":"controllers_silent"' "$T/summary.json" 2>/dev/null &&
  unmatched "$(grep -m1 "no controller appeared" "$T/launch-a.log")"
want_a=0
case $MODE in failover*) want_a=3 ;; esac
[ "$code_a" = "$want_a" ] || fail "host a's launcher exited $code_a ($want_a expected: fzm-sim met the goals)"
grep -q '"collisions":0' "$T/summary.json" || fail "collisions in the multi-host run"
grep -q '"lockstep_timeouts":0' "$T/summary.json" || fail "lockstep timeouts in the multi-host run"
grep -q "\"state_hash\":\"$EXPECTED\"" "$T/summary.json" ||
  fail "state hash differs from the single-host run's $EXPECTED"
if [ "$want_a" = 3 ]; then
  # Started once each: the killed primary was not restarted, and the backup,
  # which alone served hosts b and c, ran the whole time.
  [ "$(grep -c '^\[fzm launch\] discovery: started' "$T/launch-a.log")" = 1 ] ||
    fail "the killed primary was restarted"
  grep -q '^\[fzm launch\] discovery: killed by signal 9.*restart policy: never' "$T/launch-a.log" ||
    fail "host a's launcher did not report the primary killed"
  [ "$(grep -c '^\[fzm launch\] discovery-backup: started' "$T/launch-a.log")" = 1 ] ||
    fail "the backup Discovery Server was restarted during the run"
fi

# Host b's launcher ends by itself: the planner and navigator exit 0 at the clock's end.
await launch-b 30
[ "$CODE" = 0 ] || fail "host b's launcher exited $CODE (0 expected: planner and navigator ended at the clock's end)"

# Host c: stopping its launcher stops the logger, which closes its file.
kill -TERM "$(sed -n 's/.*(launcher pid \([0-9]*\)).*/\1/p' "$T/launch-c.log")" 2>/dev/null
await launch-c 15
[ "$CODE" = 0 ] || fail "host c's launcher exited $CODE (0 expected: stopped on request)"
"$BIN/fzm" log info "$T/run.db" >"$T/info.out" 2>&1 || fail "fzm log info: $(cat "$T/info.out")"
grep -q "fzm/mobile/state" "$T/info.out" || fail "the logger on host c recorded no robot state: $(cat "$T/info.out")"

# Every host's heartbeats, heard on host c through the server(s): one line
# per process and pid in any of fzm status's tables.
kill -TERM -- "-${PID[status]}" 2>/dev/null
await status 10
heard=$(grep '^fzm-' "$T/status.log" | awk '{print $1, $2}' | sort -u)
echo "$heard"
for name in fzm-sim fzm-planner fzm-navigator fzm-logger; do
  echo "$heard" | grep -q "^$name " || fail "fzm status on host c did not hear $name's heartbeat"
done
[ "$(echo "$heard" | grep -c '^fzm-launch ')" = 3 ] || fail "fzm status on host c did not hear the three launchers"

if [ -n "$CAPTURE" ]; then
  # The capture: stop tcpdump (it flushes), count the RTPS packets, and
  # look for the plain strings.
  kill -TERM -- "-${PID[tcpdump]}" 2>/dev/null
  await tcpdump 10
  # -n: no name lookups (they would go out on the host's own interface).
  rtps=$(tcpdump -n -r "$T/bridge.pcap" -A 2>/dev/null | grep -c "RTPS")
  echo "capture on the bridge: $(stat -c %s "$T/bridge.pcap") bytes, $rtps RTPS packets"
  [ "$rtps" -gt 2000 ] || fail "only $rtps RTPS packets on the bridge: the capture did not see the run"
  for plain in bookcase "fzm::msg::MobileState" office-multihost; do
    found=$(grep -a -o -F "$plain" "$T/bridge.pcap" | wc -l)
    echo "  '$plain': $found times"
    if [ "$MODE" = secure ]; then
      [ "$found" = 0 ] || fail "'$plain' crossed the bridge in clear in the secure run"
    else
      [ "$found" -gt 0 ] || fail "'$plain' is not in the plain run's capture: the secure run's search would prove nothing"
    fi
  done
fi

case $(basename "$PROFILE") in
  discovery-client.xml) via="through a Discovery Server" ;;
  secure.xml) via="secured, by multicast" ;;
  *) via="with $(basename "$PROFILE")" ;;
esac
echo "PASS: exp3 across three namespaces, one launcher per host, $via" \
  "(loss $LOSS, $MODE), hash $EXPECTED," \
  "$(sed -n 's/.*"wall_time_s":\([0-9.]*\).*/\1/p' "$T/summary.json") s for the run's steps"
