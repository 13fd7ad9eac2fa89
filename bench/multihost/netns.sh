# shellcheck shell=bash
# Sourced by the bench/multihost scripts: "hosts" as Linux network
# namespaces, each with a veth (eth0, 10.77.0.N/24) into a bridge that lives
# in a namespace of its own, so nothing touches this machine's interfaces
# (made by tests/multihost/netns.sh, as the multi-host tests make them).
# Needs root.
#
#   ns_setup a b c      hosts a=10.77.0.1, b=10.77.0.2, c=10.77.0.3; exits 77 when it cannot
#   ns_loss P           every host drops the share P of the packets it sends (0: none)
#   on HOST NAME CMD..  runs CMD on HOST in its own process group, output to $NS_TMP/NAME.log,
#                       with FZM_DDS_ADDRESS (the host's address), FZM_DISCOVERY_SERVER
#                       (10.77.0.1) and $NS_ENV (extra VAR=VALUE words) set; its pid in NS_LAST
#   in_ns HOST CMD..    the same in the foreground, output to the caller
#   ns_stop PID..       stops those process groups (TERM, then KILL after 0.5 s)
#   address HOST        the host's address
# The namespaces, the processes and $NS_TMP go at exit (KEEP=1 keeps $NS_TMP).

# shellcheck source=tests/multihost/netns.sh
. "$(dirname "${BASH_SOURCE[0]}")/../../tests/multihost/netns.sh"
NS_PREFIX="fzmb$$"
NS_HOSTS=()
NS_PIDS=()
NS_ENV=${NS_ENV:-}
NS_TMP=$(mktemp -d /tmp/fzm-bench-XXXXXX)

ns_stop() {
  for pid in "$@"; do kill -TERM -- "-$pid" 2>/dev/null; done
  for _ in $(seq 1 10); do
    local alive=""
    for pid in "$@"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    [ -z "$alive" ] && break
    sleep 0.05
  done
  for pid in "$@"; do kill -KILL -- "-$pid" 2>/dev/null; done
  for pid in "$@"; do wait "$pid" 2>/dev/null; done
  return 0
}

ns_cleanup() {
  ns_stop "${NS_PIDS[@]}"
  netns_delete "$NS_PREFIX" "${NS_HOSTS[@]}"
  if [ "${KEEP:-0}" = 1 ]; then echo "logs kept in $NS_TMP"; else rm -rf "$NS_TMP"; fi
}
trap ns_cleanup EXIT

address() {
  local i=1 h
  for h in "${NS_HOSTS[@]}"; do
    [ "$h" = "$1" ] && { echo "10.77.0.$i"; return; }
    i=$((i + 1))
  done
}

ns_setup() {
  [ "$(id -u)" = 0 ] || { echo "SKIP: network namespaces need root"; exit 77; }
  command -v ip >/dev/null || { echo "SKIP: no ip(8) (iproute2)"; exit 77; }
  netns_bridge "$NS_PREFIX" "$@" || { echo "SKIP: cannot create a network namespace"; exit 77; }
  NS_HOSTS=("$@")
}

ns_loss() {
  local h
  for h in "${NS_HOSTS[@]}"; do
    ip netns exec "$NS_PREFIX-$h" iptables -F OUTPUT
    [ "$1" = 0 ] && continue
    ip netns exec "$NS_PREFIX-$h" iptables -A OUTPUT -o eth0 -m statistic --mode random --probability "$1" -j DROP
  done
}

in_ns() {
  local host=$1
  shift
  # shellcheck disable=SC2086 # NS_ENV: words VAR=VALUE
  ip netns exec "$NS_PREFIX-$host" env FZM_DDS_ADDRESS="$(address "$host")" FZM_DISCOVERY_SERVER=10.77.0.1 \
    $NS_ENV "$@"
}

on() {
  local host=$1 name=$2
  shift 2
  # shellcheck disable=SC2086 # NS_ENV: words VAR=VALUE
  setsid ip netns exec "$NS_PREFIX-$host" env FZM_DDS_ADDRESS="$(address "$host")" FZM_DISCOVERY_SERVER=10.77.0.1 \
    $NS_ENV "$@" >"$NS_TMP/$name.log" 2>&1 &
  NS_LAST=$!
  NS_PIDS+=("$NS_LAST")
}

median() { sort -g | awk '{a[NR]=$1} END {if (NR == 0) print "nan"; else print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
# The value at rank ceil(q N) of the numbers on stdin.
quantile() { sort -g | awk -v q="$1" '{a[NR]=$1} END {if (NR == 0) {print "nan"; exit} i = int(q * NR); if (i < q * NR) i++; if (i < 1) i = 1; print a[i]}'; }
