#!/usr/bin/env bash
# secure_run.sh: one lockstep run of office experiment 3 (fzm-sim,
# fzm-planner, fzm-navigator, as scenarios/office/exp3.yaml starts them)
# under a profile, each process with its own identity, and the run's
# summary line. It measures the cost of DDS Security (docs/deploy.md, "DDS
# Security"):
#   tests/security/secure_run.sh BIN_DIR none                 # built-in loopback transport (SHM + UDP)
#   FZM_DDS_ADDRESS=127.0.0.1 tests/security/secure_run.sh BIN_DIR deploy/profiles/lan.xml   # UDP only
#   FZM_SECURITY_DIR=DIR tests/security/secure_run.sh BIN_DIR deploy/profiles/secure.xml     # secured
# DIR from `fzm security init DIR`. Uses domain $FZM_DOMAIN (default 201).
set -euo pipefail
if [[ $# -ne 2 || $1 == --help ]]; then
  sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'
  [[ ${1:-} == --help ]] && exit 0 || exit 2
fi
bin=$(cd "$1" && pwd)
profile=$2
here=$(cd "$(dirname "$0")/../.." && pwd)
scen=$here/scenarios/office
[[ $profile == none ]] || profile=$(cd "$(dirname "$profile")" && pwd)/$(basename "$profile")
export FZM_DOMAIN=${FZM_DOMAIN:-201}
out=$(mktemp -d /tmp/fzm-secure-run-XXXXXX)
opt=()
[[ $profile == none ]] || opt=(--profile "$profile")
cd "$scen"
FZM_IDENTITY=fzm-planner "$bin/fzm-planner" --map map.yaml "${opt[@]}" >"$out/planner.log" 2>&1 &
planner=$!
FZM_IDENTITY=fzm-navigator "$bin/fzm-navigator" --escape off "${opt[@]}" >"$out/navigator.log" 2>&1 &
nav=$!
start=$(date +%s.%N)
rc=0
FZM_IDENTITY=fzm-sim timeout 300 "$bin/fzm-sim" --scenario exp3.yaml --summary "$out/summary.json" "${opt[@]}" \
  >"$out/sim.log" 2>&1 || rc=$?
end=$(date +%s.%N)
kill "$planner" "$nav" 2>/dev/null || true
wait "$planner" "$nav" 2>/dev/null || true
grep "run ended" "$out/sim.log" | sed 's/.*run ended/run ended/'
printf 'fzm-sim exit %d; wall from start of fzm-sim to its end: %.2f s (logs: %s)\n' "$rc" "$(awk "BEGIN{print $end - $start}")" "$out"
exit "$rc"
