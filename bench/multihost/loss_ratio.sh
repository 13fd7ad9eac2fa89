#!/bin/bash
# The lockstep rate of experiment 3 across three network namespaces with
# packet loss against without, in one run, alternating (so both see the
# same machine load): tests/multihost/multihost_test.sh with LOSS 0 and
# LOSS, RUNS times each; prints each run's fzm-sim wall time, the medians
# and their ratio (lossless / lossy = the lossy rate as a share of the
# lossless one). Needs root (network namespaces) and iptables.
#
# Usage: bench/multihost/loss_ratio.sh BIN_DIR SOURCE_DIR [LOSS=0.05] [RUNS=5]
set -u
BIN=$1
SRC=$2
LOSS=${3:-0.05}
RUNS=${4:-5}
# No tcpdump on the bridge (the plain mode's capture check): timing only.
export MULTIHOST_CAPTURE=0
wall() { sed -n 's/.* \([0-9.]*\) s for 1240 steps/\1/p'; }
median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
clean=()
lossy=()
for i in $(seq 1 "$RUNS"); do
  c=$("$SRC/tests/multihost/multihost_test.sh" "$BIN" "$SRC" 0 2>&1 | tail -1 | wall)
  l=$("$SRC/tests/multihost/multihost_test.sh" "$BIN" "$SRC" "$LOSS" 2>&1 | tail -1 | wall)
  [ -n "$c" ] && [ -n "$l" ] || { echo "run $i failed (run tests/multihost/multihost_test.sh by hand)"; exit 1; }
  echo "run $i: lossless ${c} s, loss $LOSS ${l} s"
  clean+=("$c")
  lossy+=("$l")
done
mc=$(printf '%s\n' "${clean[@]}" | median)
ml=$(printf '%s\n' "${lossy[@]}" | median)
echo "median fzm-sim wall time for 1240 steps: lossless $mc s, loss $LOSS $ml s"
awk -v c="$mc" -v l="$ml" 'BEGIN {printf "lockstep rate with loss / without: %.2f (target >= 0.50)\n", c / l}'
