# shellcheck shell=bash
# Sourced by the multi-host tests (tests/multihost/*.sh) and benchmarks
# (bench/multihost/netns.sh): "hosts" as Linux network namespaces, each with
# a veth (eth0) into a bridge (br0) that lives in a namespace of its own, so
# nothing touches this machine's interfaces. Needs root.
#
#   netns_bridge PREFIX HOST...   makes namespace PREFIX-br with the bridge,
#                                 and PREFIX-HOST for each HOST, its eth0 at
#                                 10.77.0.N/24 (N: the HOST's place, from 1)
#                                 and lo up; status 1, and nothing made,
#                                 when the first namespace cannot be created
#   netns_delete PREFIX HOST...   kills what still runs in them, deletes them

netns_bridge() {
  local prefix=$1 h n=1
  shift
  ip netns add "$prefix-br" 2>/dev/null || return 1
  ip -n "$prefix-br" link set lo up
  ip -n "$prefix-br" link add br0 type bridge
  ip -n "$prefix-br" link set br0 up
  for h in "$@"; do
    ip netns add "$prefix-$h"
    ip -n "$prefix-br" link add "v$h" type veth peer name eth0 netns "$prefix-$h"
    ip -n "$prefix-br" link set "v$h" master br0 up
    ip -n "$prefix-$h" addr add "10.77.0.$n/24" dev eth0
    ip -n "$prefix-$h" link set eth0 up
    ip -n "$prefix-$h" link set lo up
    n=$((n + 1))
  done
}

netns_delete() {
  local prefix=$1 ns pid
  shift
  for ns in "$@" br; do
    for pid in $(ip netns pids "$prefix-$ns" 2>/dev/null); do kill -KILL "$pid" 2>/dev/null; done
  done
  for ns in "$@" br; do ip netns del "$prefix-$ns" 2>/dev/null; done
  return 0
}
