#!/usr/bin/env bash
# The layering check itself, tested on small trees made here: it must fail
# on a Fast DDS include in a core file, on an include from sim/ into a
# service and from one service into another, and on a stale known entry;
# and pass on a clean tree.
set -euo pipefail
check=$(cd "$(dirname "$0")" && pwd)/check_layers.sh
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "selftest: $*" >&2; exit 1; }

mk() {  # mk FILE LINE...: a file in the scratch tree
  local f=$tmp/tree/$1; shift; mkdir -p "$(dirname "$f")"; printf '%s\n' "$@" > "$f"
}
reset() { rm -rf "$tmp/tree"; mkdir -p "$tmp/tree"/{common,sim,services,deploy}
  mk services/navigator/core/src/step.cpp '#include "fzm/navigator/step.hpp"' '#include "fzm/fuzzy/engine.hpp"' '#include <vector>'
  mk services/navigator/dds/src/node.cpp '#include "fzm/dds/participant.hpp"' '#include "fzm/msg/mobile.h"'
  mk sim/core/src/world.cpp '#include "fzm/sim/world.hpp"' '#include "fzm/geometry/pose.hpp"'
  mk services/cli/main.cpp '#include "fzm/sim/run.hpp"' '#include "fzm/logger/cli.hpp"'; }
expect() {  # expect STATUS PATTERN [ARGS...]
  local want=$1 pattern=$2; shift 2; local out status=0
  out=$("$check" --root "$tmp/tree" "$@" 2>&1) || status=$?
  [[ $status == "$want" ]] || fail "exit $status, want $want; output: $out"
  [[ -z "$pattern" ]] || grep -q -- "$pattern" <<<"$out" || fail "no '$pattern' in: $out"
}

reset; expect 0 "0 include(s) against the rules"
reset; mk services/navigator/core/src/bad.cpp '#include <fastdds/dds/publisher/DataWriter.hpp>'
expect 1 "services/navigator/core/src/bad.cpp:1: core includes DDS: fastdds/dds/publisher/DataWriter.hpp"
reset; mk sim/core/include/fzm/sim/bad.hpp '#include "fzm/msg/mobilePubSubTypes.h"'
expect 1 "core includes DDS"
reset; mk sim/dds/src/bad.cpp '' '#include "fzm/navigator/params.hpp"'
expect 1 "sim/dds/src/bad.cpp:2: sim includes service:navigator"
reset; mk services/logger/plot/src/bad.cpp '#include "fzm/arm/figure.hpp"'
expect 1 "service includes another service (arm)"
reset; mk common/figures/src/bad.cpp '#include "fzm/planner/map.hpp"'
expect 1 "common includes service:planner"
reset; mk services/logger/plot/src/bad.cpp '#include "fzm/arm/figure.hpp"'
printf '%s\n' 'services/logger/plot/src/bad.cpp -> fzm/arm/figure.hpp' > "$tmp/known"
expect 0 "known:" --known "$tmp/known"
reset; expect 1 "STALE:" --known "$tmp/known"
echo "selftest: all cases behave"
