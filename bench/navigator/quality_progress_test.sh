#!/usr/bin/env bash
# fzm-bench-navigator-quality's progress line (fzm/app/progress.hpp): drawn
# on a terminal, absent in a log, and the results the same either way.
#
#   quality_progress_test.sh BENCH WORKDIR
#
# Runs two rooms of the default row twice: with standard output and error
# to files (standard error must stay empty, standard output must hold the
# row), then on a pseudo-terminal (script(1), util-linux): the output must
# show the progress line ("2/2" rooms) and, with the line taken out, be the
# same text as the file run's standard output.
set -euo pipefail
bench=$1
work=$2
mkdir -p "$work"
args=(--rows default --seeds 2 --kinematics omni)
fail() { echo "FAIL: $*" >&2; exit 1; }

status=0
"$bench" "${args[@]}" >"$work/out.txt" 2>"$work/err.txt" || status=$?
# 0: targets met; 3: not met (two rooms decide nothing). Anything else is an error.
[[ $status == 0 || $status == 3 ]] || { cat "$work/err.txt" >&2; fail "bench exited $status"; }
grep -q '^| omni | \*\*default (0.10), static\*\* | 2 | ' "$work/out.txt" || {
  cat "$work/out.txt" >&2
  fail "no default row in standard output"
}
[[ ! -s "$work/err.txt" ]] || { od -c "$work/err.txt" | head >&2; fail "standard error is not empty in a log"; }
if grep -q $'\e' "$work/out.txt"; then fail "an escape sequence in standard output"; fi

# On a terminal: stdout and stderr both on the pty, as a user sees them.
printf -v cmd '%q ' "$bench" "${args[@]}"
tstatus=0
TERM=xterm SHELL=/bin/sh script -qefc "$cmd" /dev/null >"$work/tty.raw" </dev/null || tstatus=$?
[[ $tstatus == "$status" ]] || fail "on a terminal the bench exited $tstatus, in a log $status"
grep -q $'\r\e\\[Kfzm-bench-navigator-quality  100%  2/2' "$work/tty.raw" || {
  od -c "$work/tty.raw" | head -40 >&2
  fail "no progress line on the terminal"
}
grep -q $'\r\e\\[Kfzm-bench-navigator-quality   50%  1/2  .*row 1/1 default, omni' "$work/tty.raw" ||
  fail "the progress line does not name the row"
# Take the line out (each drawing, then each erasure) and the terminal's
# CR LF back to LF: what is left must be the log's standard output.
perl -pe 's/\r\e\[Kfzm-bench-navigator-quality[^\r\n]*//g; s/\r\e\[K//g; s/\r\n/\n/g' \
  "$work/tty.raw" >"$work/tty.txt"
diff -u "$work/out.txt" "$work/tty.txt" >&2 || fail "the results differ between a terminal and a log"
echo "ok: quiet in a log, a progress line on a terminal, the same results"
