# The whole office system of the chapter's §5.3 (docs/planner.md): the
# simulator in lockstep, the fuzzy navigator, the planner (topological and
# geometric levels), the logger and a watcher that prints the mission and
# draws its figure. Format: docs/launch.md.
#
#   build/bin/fzm launch deploy/office.yaml                      # experiment 3
#   FZM_SCENARIO=scenarios/office/d7_closed.yaml build/bin/fzm launch deploy/office.yaml
#
# Paths are relative to the repository (working_dir: ..). The run ends when
# fzm-sim does (the mission arrived, or the scenario's step limit): fzm-sim
# is the one required process; the launch's exit code is 0 when it met the
# scenario's goals.
name: office
stop_grace_s: 3
processes:
  - name: planner
    command: fzm-planner
    args: [--map, scenarios/office/map.yaml, --log-level, "${FZM_PLANNER_LOG:-warn}"]
    working_dir: ..
    required: false
    restart: {policy: on-failure, limit: 2, backoff_s: 0.5}
  - name: navigator
    command: fzm-navigator
    # Under the planner: stuck is reported upward and replanned, no local escape.
    args: [--exit-on-clock-end, --escape, "off", --log-level, warn]
    working_dir: ..
    required: false
  - name: logger
    command: fzm-logger
    args: [-o, "${FZM_RECORD:-/tmp/fzm-office.db}", --label, office, --log-level, warn]
    working_dir: ..
    required: false
  - name: watch
    command: fzm-mission-watch
    args: [--out, "${FZM_FIGURE:-/tmp/fzm-office.png}", --csv, "${FZM_PATH_CSV:-/tmp/fzm-office-path.csv}",
           --title, "${FZM_TITLE:-fuzzymotion: office mission}", --log-level, warn]
    working_dir: ..
    required: false
  - name: sim
    command: fzm-sim
    # Step 0 waits until planner, navigator, logger and watch read the states.
    args: [--scenario, "${FZM_SCENARIO:-scenarios/office/exp3.yaml}", --min-subscribers, "4",
           --summary, "${FZM_SUMMARY:-/tmp/fzm-office-summary.json}"]
    working_dir: ..
