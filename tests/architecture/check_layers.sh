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

# Which area a project header belongs to, by its include path.
common_libs='app|config|dds|figures|fuzzy|geometry|process|contract'
area_of_header() {
  case "$1" in
    fzm/msg/*) echo idl ;;
    fzm/sim/*) echo sim ;;
    fzm/launcher/*) echo deploy ;;
    fzm/arm/*|fzm/navigator/*|fzm/planner/*|fzm/logger/*|fzm/cli/*) echo "service:${1#fzm/}" | sed 's|/.*||' ;;
    fzm/testing/*|fzm/bench/*) echo tests ;;
    fzm/*) if [[ "$1" =~ ^fzm/($common_libs)/ ]]; then echo common; else echo unknown; fi ;;
    *) echo external ;;
  esac
}

# DDS-free folders: every core/ folder and the libraries that promise no DDS.
is_core_file() {
  [[ "$1" == */core/* ]] && return 0
  [[ "$1" =~ ^common/(fuzzy|config|geometry|process|contract)/ ]] && [[ "$1" != */cli/* ]] && return 0
  [[ "$1" =~ ^services/planner/(map|topological|geometric)/ ]] && return 0
  return 1
}
is_dds_header() {
  [[ "$1" =~ ^(fastdds|fastrtps|fastcdr)/ ]] || [[ "$1" == fzm/msg/* && "$1" != fzm/msg/idl_sources.hpp ]] ||
    [[ "$1" == *PubSubTypes.h ]] || [[ "$1" =~ ^fzm/(dds|app)/ && "$1" != fzm/app/cli_context.hpp ]]
}

violations=()
while IFS= read -r file; do
  while IFS=: read -r line header; do
    [[ -z "$header" ]] && continue
    area=$(area_of_header "$header")
    rule=""
    if is_core_file "$file" && is_dds_header "$header"; then
      rule="core includes DDS"
    else
      case "$file" in
        common/*)
          [[ "$area" =~ ^(sim|deploy|service:.*|tests)$ ]] && rule="common includes ${area}" ;;
        sim/*)
          [[ "$area" =~ ^(deploy|service:.*|tests)$ ]] && rule="sim includes ${area}" ;;
        services/cli/*) ;;  # the composition root of `fzm`: may link every area
        services/*)
          own="service:$(echo "$file" | cut -d/ -f2)"
          if [[ "$area" == sim || "$area" == deploy || "$area" == tests ]]; then
            rule="service includes ${area}"
          elif [[ "$area" == service:* && "$area" != "$own" ]]; then
            rule="service includes another service (${area#service:})"
          fi ;;
        deploy/*)
          [[ "$area" =~ ^(sim|service:.*|tests)$ ]] && rule="deploy includes ${area}" ;;
      esac
    fi
    [[ -n "$rule" ]] && violations+=("$file:$line: $rule: $header")
  done < <(grep -nE '^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"]' "$file" |
           sed -E 's/^([0-9]+):[[:space:]]*#[[:space:]]*include[[:space:]]*[<"]([^>"]*)[>"].*/\1:\2/' |
           grep -E '^[0-9]+:(fzm/|fastdds/|fastrtps/|fastcdr/|.*PubSubTypes\.h)' || true)
done < <(find common sim services deploy -type f \( -name '*.hpp' -o -name '*.h' -o -name '*.cpp' -o -name '*.cxx' \) | sort)

declare -A listed=()
if [[ -n "$known" ]]; then
  while IFS= read -r entry; do
    [[ -z "$entry" || "$entry" == \#* ]] && continue
    listed["$entry"]=0
  done < "$known"
fi

status=0
for v in "${violations[@]+"${violations[@]}"}"; do
  file=${v%%:*}
  header=${v##*: }
  key="$file -> $header"
  if [[ -n "${listed[$key]+x}" ]]; then
    listed["$key"]=1
    echo "known:     $v"
  else
    echo "VIOLATION: $v"
    status=1
  fi
done
for key in "${!listed[@]}"; do
  if [[ "${listed[$key]}" == 0 ]]; then
    echo "STALE:     '$key' is listed as a known violation but no longer occurs: remove it from $known"
    status=1
  fi
done
echo "check_layers: ${#violations[@]} include(s) against the rules, $(( ${#violations[@]} - ${#listed[@]} < 0 ? 0 : ${#violations[@]} - ${#listed[@]} )) not known; exit ${status}"
exit $status
