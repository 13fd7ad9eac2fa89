#!/usr/bin/env bash
# deploy/progress.sh, the condensed progress of deploy/test.sh and
# deploy/demo.sh: off a terminal, one line per further 10 % of make's
# "[ NN%]" lines, a closing line, the whole output in the log; on failure
# the command's status, the log's tail and its first error lines.
set -euo pipefail
source "$1/deploy/progress.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat >"$tmp/make.sh" <<'MAKE'
for i in 3 12 27 33 50 61 78 90 100; do
  echo "[ $i%] Building CXX object services/x/CMakeFiles/fzm_x.dir/src/f$i.cpp.o"
  echo "compiler chatter $i"
done
if [[ ${1:-} == fail ]]; then echo "f.cpp:3:1: error: expected ';'"; exit 3; fi
MAKE
fail() { echo "progress_test: $*"; exit 1; }

out=$(progress_run build "$tmp/ok.log" bash "$tmp/make.sh")
[[ $(grep -c '^build ' <<<"$out") -le 12 ]] || fail "too many lines: $out"
grep -q '^build 100%' <<<"$out" || fail "no 100 % line: $out"
grep -q '^build done in ' <<<"$out" || fail "no closing line: $out"
grep -q 'chatter' <<<"$out" && fail "compiler output shown: $out"
[[ $(grep -c chatter "$tmp/ok.log") -eq 9 ]] || fail "log incomplete"

status=0
out=$(progress_run build "$tmp/bad.log" bash "$tmp/make.sh" fail) || status=$?
[[ $status -eq 3 ]] || fail "status $status, not the command's 3"
grep -q 'build FAILED (exit 3)' <<<"$out" || fail "no failure line: $out"
grep -q "error: expected ';'" <<<"$out" || fail "error line not shown: $out"
echo "progress_test: ok"
