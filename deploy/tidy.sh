#!/usr/bin/env bash
# Runs clang-tidy with the repository's .clang-tidy over the project's own
# translation units in a compile database, two at a time. Generated code
# under the build directory is skipped. Slow (a minute or more per file on a
# small machine): not a ctest; run it before a merge that touches many files.
#
#   deploy/tidy.sh [-b BUILD_DIR] [-j JOBS] [PATH_REGEX]
#
# BUILD_DIR (default build/) must hold compile_commands.json (configure with
# -DCMAKE_EXPORT_COMPILE_COMMANDS=ON) and the generated message headers
# (build any target that links fzm_msgs first). PATH_REGEX keeps only the
# sources whose path relative to the repository matches, e.g. '^sim/'.
# Exit status: 0 clean, 1 a finding (every check is an error), 2 usage.
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
build=$root/build
jobs=2
while getopts "b:j:h" opt; do
  case $opt in
    b) build=$(cd "$OPTARG" && pwd) ;;
    j) jobs=$OPTARG ;;
    *) sed -n '2,13p' "$0" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
filter=${1:-.}

# Sources clang 14 cannot compile against GCC 12's libstdc++ (clang-tidy
# would report a compiler error there, not a finding): fzm::logger::Value
# holds std::vector<std::pair<std::string, Value>> while Value is still
# incomplete (GCC accepts it, clang does not). Drop a file from the pattern
# once it compiles with clang; never add one to hide a finding.
skip='^(services/logger/(core/src/(cdr|format|readback)|dds/src/live)|tests/logger/(cdr_test|format_test|record_test|mcap_fixture))\.cpp$'

db=$build/compile_commands.json
[[ -f $db ]] || { echo "tidy.sh: no $db (configure with -DCMAKE_EXPORT_COMPILE_COMMANDS=ON)" >&2; exit 2; }
tidy=$(command -v clang-tidy-14 || command -v clang-tidy || true)
[[ -n $tidy ]] || { echo "tidy.sh: clang-tidy not found (apt-get install clang-tidy)" >&2; exit 2; }

# The project's sources in the database, relative to the root, outside build/.
mapfile -t files < <(python3 - "$db" "$root" "$build" "$filter" "$skip" <<'PY'
import json, os, re, sys
db, root, build, pattern, skip = sys.argv[1:]
seen = set()
for entry in json.load(open(db)):
    path = os.path.realpath(os.path.join(entry["directory"], entry["file"]))
    if not path.startswith(root + "/") or path.startswith(build + "/"):
        continue
    rel = os.path.relpath(path, root)
    if rel in seen or not re.search(pattern, rel) or re.search(skip, rel):
        continue
    seen.add(rel)
    print(rel)
PY
)
[[ ${#files[@]} -gt 0 ]] || { echo "tidy.sh: no source matches '$filter'" >&2; exit 2; }
echo "tidy.sh: ${#files[@]} file(s), $jobs at a time, $tidy" >&2

# GCC's flags: clang does not know some warnings, and -Werror would turn
# clang's own warnings (not the agreed checks) into failures. One line per
# file as it starts; clang-tidy's "N warnings generated" counts are dropped
# (they count the suppressed warnings of system and generated headers).
cd "$root"
set +e
printf '%s\0' "${files[@]}" |
  xargs -0 -P "$jobs" -n 1 bash -c 'echo "tidy.sh: ${!#}"; exec "$@" 2>&1' tidy \
    "$tidy" -p "$build" --quiet --extra-arg=-Wno-unknown-warning-option --extra-arg=-Wno-error \
    --extra-arg=-Wno-unused-command-line-argument |
  grep --line-buffered -v '^[0-9]* warnings\? generated\.$'
status=${PIPESTATUS[1]}
set -e
if [[ $status -ne 0 ]]; then
  echo "tidy.sh: findings (above)" >&2
  exit 1
fi
echo "tidy.sh: clean" >&2
