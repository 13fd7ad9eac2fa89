#!/usr/bin/env bash
# Nothing of ours may leave the host: while two processes discover each other
# and exchange samples through the project's factory (the latency harness,
# and a service with heartbeats), capture RTPS and IGMP on every interface
# that is up except loopback. The capture must stay empty.
# Usage: no_leak_test.sh BIN_DIR [COMMAND ARGS...]
# With a COMMAND, that runs (with FZM_DOMAIN set to the leased domain) in
# place of the two programs, under the same capture, and must succeed too
# (examples/cyclone_navigator: a run with another DDS implementation).
set -euo pipefail
bin=$1
shift
command=("$@")
if [[ $(id -u) -ne 0 ]]; then
  echo "no_leak_test: needs root for tcpdump; skipped"
  exit 77
fi
mapfile -t ifaces < <(ip -o link show up | awk -F': ' '{print $2}' | sed 's/@.*//' | grep -v '^lo$' || true)
if ((${#ifaces[@]} == 0)); then
  echo "no_leak_test: no interface but loopback is up; nothing can leak"
  exit 0
fi
tmp=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$tmp"
}
trap cleanup EXIT

# RTPS packets start with the magic "RTPS" (0x52545053) right after the UDP header.
filter='igmp or (udp and udp[8:4] = 0x52545053)'
for i in "${ifaces[@]}"; do
  tcpdump -i "$i" -n -U -w "$tmp/$i.pcap" "$filter" 2>"$tmp/$i.log" &
  pids+=($!)
done
for i in "${ifaces[@]}"; do
  for _ in $(seq 100); do grep -q "listening on" "$tmp/$i.log" && break; sleep 0.05; done
  grep -q "listening on" "$tmp/$i.log" || { echo "tcpdump on $i did not start:"; cat "$tmp/$i.log"; exit 1; }
done

# A free domain, leased like the C++ harness does (flock on its lock file).
mkdir -p /tmp/fzm-test-domains
domain=""
for id in $(shuf -i 1-232); do
  exec {lock}>"/tmp/fzm-test-domains/$id.lock"
  if flock -n "$lock"; then domain=$id; break; fi
  exec {lock}>&-
done
[[ -n $domain ]] || { echo "no free domain"; exit 1; }
command_status=0
if ((${#command[@]})); then
  FZM_DOMAIN=$domain timeout 120 "${command[@]}" || command_status=$?
else
  FZM_DOMAIN=$domain timeout 60 "$bin/fzm-bench-latency" --count 300 --warmup 30 --sizes 64 1024 >/dev/null
  FZM_DOMAIN=$domain timeout 20 "$bin/fzm-test-peer" --mode idle >/dev/null 2>&1 &
  peer=$!
  sleep 3
  kill -TERM "$peer"
  wait "$peer" || true
fi
sleep 0.5

for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done
wait "${pids[@]}" 2>/dev/null || true
pids=()
leaked=0
for i in "${ifaces[@]}"; do
  n=$(tcpdump -r "$tmp/$i.pcap" -n 2>/dev/null | wc -l)
  echo "interface $i: $n RTPS/IGMP packets"
  if ((n > 0)); then
    tcpdump -r "$tmp/$i.pcap" -n 2>/dev/null | head -5
    leaked=1
  fi
done
if ((command_status != 0)); then
  echo "no_leak_test: the command failed (status $command_status): ${command[*]}"
  exit 1
fi
exit $leaked
