#!/usr/bin/env bash
# The layering rules of docs/architecture.md, checked on the source tree.
#
#   check_layers.sh [--root DIR] [--known FILE]
#
# Reads every C++ file under DIR's common/, sim/, services/ and deploy/ and
# checks each #include of a project or Fast DDS header against the arrows the
# architecture allows. Prints one line per violation ("file:line: rule:
# include") and exits 1 when there is any that FILE (known violations, one
# "file -> header" a line) does not list, or when FILE lists one that no
# longer occurs (the list only shrinks). tests/ and bench/ sit on top of
# everything and are not checked.
set -euo pipefail

root=$(cd "$(dirname "$0")/../.." && pwd)
known=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --root) root=$2; shift 2 ;;
    --known) known=$2; shift 2 ;;
    -h|--help) sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "check_layers.sh: unknown argument '$1' (try --help)" >&2; exit 2 ;;
  esac
done
[[ -z "$known" ]] || known=$(cd "$(dirname "$known")" && pwd)/$(basename "$known")
cd "$root"

# One pass: every #include line of the checked folders, classified by awk
# (one process, not one per include, so the check takes well under a second).
mapfile -t violations < <(
  grep -rnE '^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"]' common sim services deploy \
       --include='*.hpp' --include='*.h' --include='*.cpp' --include='*.cxx' 2>/dev/null | sort -t: -k1,1 -k2,2n |
  awk '
    function area_of(h,   a) {
      if (h ~ /^fzm\/msg\//) return "idl"
      if (h ~ /^fzm\/sim\//) return "sim"
      if (h ~ /^fzm\/launcher\//) return "deploy"
      if (h ~ /^fzm\/(arm|navigator|planner|logger|cli)\//) { a = h; sub(/^fzm\//, "", a); sub(/\/.*/, "", a); return "service:" a }
      if (h ~ /^fzm\/(testing|bench)\//) return "tests"
      if (h ~ /^fzm\/(app|config|dds|figures|fuzzy|geometry|process|contract|lockstep)\//) return "common"
      if (h ~ /^fzm\//) return "unknown"
      return "external"
    }
    # DDS-free folders: every core/ folder and the libraries that promise no DDS.
    function is_core(f) {
      if (f ~ /\/core\//) return 1
      if (f ~ /^common\/(fuzzy|config|geometry|process|contract|lockstep)\// && f !~ /\/cli\//) return 1
      if (f ~ /^services\/planner\/(map|topological|geometric|levels)\//) return 1
      return 0
    }
    function is_dds(h) {
      if (h ~ /^(fastdds|fastrtps|fastcdr)\//) return 1
      if (h ~ /^fzm\/msg\// && h != "fzm/msg/idl_sources.hpp") return 1
      if (h ~ /PubSubTypes\.h$/) return 1
      if (h ~ /^fzm\/(dds|app)\// && h != "fzm/app/cli_context.hpp") return 1
      return 0
    }
    {
      # file:line:text; the header is what stands between the first < or " and the next > or ".
      file = $0; sub(/:.*/, "", file)
      rest = substr($0, length(file) + 2); line = rest; sub(/:.*/, "", line)
      text = substr(rest, length(line) + 2)
      h = text; sub(/^[^<"]*[<"]/, "", h); sub(/[>"].*$/, "", h)
      if (h !~ /^(fzm\/|fastdds\/|fastrtps\/|fastcdr\/)/ && h !~ /PubSubTypes\.h$/) next
      area = area_of(h); rule = ""
      if (is_core(file) && is_dds(h)) rule = "core includes DDS"
      else if (file ~ /^common\//) { if (area ~ /^(sim|deploy|service:.*|tests)$/) rule = "common includes " area }
      else if (file ~ /^sim\//) { if (area ~ /^(deploy|service:.*|tests)$/) rule = "sim includes " area }
      else if (file ~ /^services\/cli\//) { }  # the composition root of `fzm`: may link every area
      else if (file ~ /^services\//) {
        own = file; sub(/^services\//, "", own); sub(/\/.*/, "", own)
        if (area == "sim" || area == "deploy" || area == "tests") rule = "service includes " area
        else if (area ~ /^service:/ && area != "service:" own) { a = area; sub(/^service:/, "", a); rule = "service includes another service (" a ")" }
      }
      else if (file ~ /^deploy\//) { if (area ~ /^(sim|service:.*|tests)$/) rule = "deploy includes " area }
      if (rule != "") print file ":" line ": " rule ": " h
    }')

declare -A listed=()
if [[ -n "$known" ]]; then
  while IFS= read -r entry; do
    [[ -z "$entry" || "$entry" == \#* ]] && continue
    listed["$entry"]=0
  done < "$known"
fi

status=0
unknown=0
for v in "${violations[@]+"${violations[@]}"}"; do
  file=${v%%:*}
  header=${v##*: }
  key="$file -> $header"
  if [[ -n "${listed[$key]+x}" ]]; then
    listed["$key"]=1
    echo "known:     $v"
  else
    echo "VIOLATION: $v"
    unknown=$((unknown + 1))
    status=1
  fi
done
for key in "${!listed[@]}"; do
  if [[ "${listed[$key]}" == 0 ]]; then
    echo "STALE:     '$key' is listed as a known violation but no longer occurs: remove it from $known"
    status=1
  fi
done
echo "check_layers: ${#violations[@]} include(s) against the rules, ${unknown} not known; exit ${status}"
exit $status
