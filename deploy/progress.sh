# Sourced by deploy/test.sh and deploy/demo.sh: runs a long step with its
# whole output kept in a log file, and shows a condensed progress line
# instead of hundreds of compiler lines (or of silence).
#
#   progress_run LABEL LOG COMMAND [ARGS...]
#
# On a terminal: one line, rewritten in place, e.g.
#   build  42%  1m12s  services/navigator/core/src/controllers.cpp
# Elsewhere (CI logs, pipes): a line each time another 10 % is done.
# Either way a last line says how it ended and how long it took. On failure
# the log's last 60 lines follow, then its first 20 error lines, with its
# path; the command's exit
# status is returned. Understands make's "[ 42%] Building ..." lines (CMake's
# Makefile generator); other output only counts as activity.

progress_elapsed() {
  local s=$(($SECONDS - $1))
  printf '%dm%02ds' $((s / 60)) $((s % 60))
}

progress_run() {
  local label=$1 log=$2
  shift 2
  local start=$SECONDS tty=0 width=100 shown=-10 pct=0 what="" line
  if [[ -t 1 ]]; then
    tty=1
    width=$(tput cols 2>/dev/null || echo 100)
  fi
  local re='^\[ *([0-9]+)%\] (Building|Linking) [A-Za-z+]+ (object|shared library|static library|executable) (.*)$'
  : >"$log"
  # The pipeline's status is the command's (PIPESTATUS), whatever -e/pipefail say.
  set +e
  "$@" 2>&1 | tee -a "$log" | while IFS= read -r line; do
    if [[ $line =~ $re ]]; then
      pct=${BASH_REMATCH[1]}
      what=${BASH_REMATCH[4]}
      # CMake's object paths: dir/CMakeFiles/target.dir/src/file.cpp.o -> dir/src/file.cpp
      what=${what/\/CMakeFiles\/*.dir\//\/}
      what=${what%.o}
    fi
    if ((tty)); then
      local text
      text=$(printf '%s %3d%%  %s  %s' "$label" "$pct" "$(progress_elapsed "$start")" "$what")
      printf '\r\033[K%s' "${text:0:$((width - 1))}"
    elif ((pct >= shown + 10)); then
      shown=$((pct / 10 * 10))
      printf '%s %3d%%  %s\n' "$label" "$shown" "$(progress_elapsed "$start")"
    fi
  done
  local status=${PIPESTATUS[0]}
  set -e
  ((tty)) && printf '\r\033[K'
  if ((status == 0)); then
    printf '%s done in %s (log: %s)\n' "$label" "$(progress_elapsed "$start")" "$log"
  else
    printf '%s FAILED (exit %d) after %s; the last lines of %s:\n' "$label" "$status" \
      "$(progress_elapsed "$start")" "$log"
    tail -n 60 "$log"
    if grep -q -E '(error|Error)' "$log"; then
      echo "-- the first error lines of $log:"
      grep -n -m 20 -E '(error|Error)' "$log" || true
    fi
  fi
  return "$status"
}
