#!/bin/bash
# The DDS round-trip floor across two network namespaces (UDP over a veth
# bridge) against the same on one host, in one run: fzm-bench-latency's
# ping side on host a (10.77.0.1) and its pong side on host b (10.77.0.2),
# then both on host a, each pair with the same profile; plus the project's
# default (no --profile: loopback UDP and shared memory) on host a as the
# single-host reference. ROUNDS times (default 3), every pair in turn, so
# all see the same machine load; prints, per pair and size, the median over
# the rounds of fzm-bench-latency's median, p99 and max (COUNT round trips
# each after WARMUP), the samples lost, and the ratios of the medians and of
# the p99s against the same profile on one host.
#
# Profiles: PROFILE (default deploy/profiles/discovery-client.xml, with a
# Discovery Server on host a) and, if set, PROFILE2 (e.g.
# deploy/profiles/lan.xml, or a secure profile: the ratio secure / plain is
# then the one of the two "two namespaces" rows). NS_ENV adds VAR=VALUE
# words to every process's environment (a secure profile's variables).
# Needs root (network namespaces); exit 77 when they cannot be made.
#
# Usage: bench/multihost/rtt.sh BIN_DIR SOURCE_DIR [COUNT=5000] [WARMUP=500] [ROUNDS=3]
set -u
BIN=$1
SRC=$2
COUNT=${3:-5000}
WARMUP=${4:-500}
ROUNDS=${5:-3}
PROFILES=("${PROFILE:-$SRC/deploy/profiles/discovery-client.xml}")
[ -n "${PROFILE2:-}" ] && PROFILES+=("$PROFILE2")
# shellcheck source=netns.sh
. "$(dirname "$0")/netns.sh"
command -v fastdds >/dev/null || { echo "SKIP: no fastdds tool (fastdds-tools)"; exit 77; }
ns_setup a b
export FZM_DOMAIN=0
on a discovery fastdds discovery -i 0 -l 10.77.0.1 -p 11811
sleep 0.5

# One pair: $1 label, $2 ping host, $3 pong host, $4 profile ("" for the default).
pair() {
  local label=$1 ping=$2 pong=$3 profile=$4 opt=()
  [ -n "$profile" ] && opt=(--profile "$profile")
  on "$pong" "pong-$label" "$BIN/fzm-bench-latency" --role pong "${opt[@]}"
  local pong_pid=$NS_LAST
  in_ns "$ping" timeout 300 "$BIN/fzm-bench-latency" --role ping "${opt[@]}" --count "$COUNT" --warmup "$WARMUP" \
    >"$NS_TMP/ping-$label.out" 2>&1 || { echo "ping $label failed: $(tail -3 "$NS_TMP/ping-$label.out")"; exit 1; }
  ns_stop "$pong_pid"
  # "| 64 B payload | samples | median | p90 | p99 | max | lost |" -> label size median p99 max lost
  awk -v l="$label" -F'|' '/B payload/ {t = $2; sub(/^ */, "", t); sub(/ payload *$/, "", t); gsub(/ /, "_", t);
    print l, t, $4 + 0, $6 + 0, $7 + 0, $8 + 0}' "$NS_TMP/ping-$label.out" >>"$NS_TMP/rows"
}

for r in $(seq 1 "$ROUNDS"); do
  pair "default,one-host" a a ""
  for p in "${PROFILES[@]}"; do
    name=$(basename "$p" .xml)
    pair "$name,one-host" a a "$p"
    pair "$name,two-namespaces" a b "$p"
  done
done

echo "fzm-bench-latency, $ROUNDS rounds of $COUNT round trips per size after $WARMUP, reliable keep-last-1;"
echo "round trip in us, the median over the rounds of each round's figure; lost: the sum"
echo
echo "| profile | where | payload | median us | p99 us | max us | lost | median / one host | p99 / one host |"
echo "|---|---|---|---|---|---|---|---|---|"
# Rows in the order first measured; each figure the median over the rounds.
awk '!seen[$1 " " $2]++ {print $1, $2}' "$NS_TMP/rows" | while read -r label size; do
  sel() { awk -v l="$label" -v s="$size" -v c="$1" '$1 == l && $2 == s {print $c}' "$NS_TMP/rows"; }
  echo "$label $size $(sel 3 | median) $(sel 4 | median) $(sel 5 | median) $(sel 6 | awk '{t += $1} END {print t}')"
done >"$NS_TMP/summary"
awk '{split($1, k, ","); key = k[1] " " $2; if (k[2] == "one-host") {m[key] = $3; q[key] = $4}
  r1 = (k[2] != "one-host" && m[key] > 0) ? sprintf("%.2f", $3 / m[key]) : "1";
  r2 = (k[2] != "one-host" && q[key] > 0) ? sprintf("%.2f", $4 / q[key]) : "1";
  where = (k[2] == "one-host") ? "one namespace (127.0.0.1)" : "two namespaces (veth bridge)";
  sub(/_/, " ", $2); printf "| %s | %s | %s | %.1f | %.1f | %.1f | %s | %s | %s |\n", k[1], where, $2, $3, $4, $5, $6, r1, r2}' "$NS_TMP/summary"
