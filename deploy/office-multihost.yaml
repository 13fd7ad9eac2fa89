# The office system of deploy/office.yaml split over three hosts, with a
# Fast DDS Discovery Server and its backup as processes of the deployment
# (docs/deploy.md, "Per-host deployment files"). One file for the whole
# system; each host's launcher starts and supervises only its own part:
#
#   host a: fzm launch --host a deploy/office-multihost.yaml  # discovery servers, fzm-sim
#   host b: fzm launch --host b deploy/office-multihost.yaml  # fzm-planner, fzm-navigator
#   host c: fzm launch --host c deploy/office-multihost.yaml  # fzm-logger
#
# On every host first:
#   export FZM_DDS_ADDRESS=<this host's address> FZM_DISCOVERY_SERVER=<host a's address>
# (--host can also come from $FZM_HOST). Every fzm process is a client of
# the servers through deploy/profiles/discovery-client.xml (or the profile in
# $FZM_DDS_PROFILE, relative to this directory), which lists both: the
# primary (id 0, port 11811) and the backup (id 1, port 11812).
#
# Secured (docs/deploy.md, "DDS Security"): FZM_DDS_PROFILE=profiles/secure.xml
# and FZM_SECURITY_DIR=<the host's copy of `fzm security init`'s directory>;
# each process below names its identity (FZM_IDENTITY), and the launcher
# itself and fzm status use the one in the host's environment (fzm-tools).
# The secure profile discovers by multicast: Fast DDS 2.9 cannot secure a
# Discovery Server (docs/deploy.md), so the servers then carry nothing.
#
# The run ends when fzm-sim does: host a's launcher then stops the servers;
# host b's ends when the planner and the navigator have ended on the clock's
# end; host c's logger records until its launcher is stopped (Ctrl-C,
# SIGTERM). Tested by tests/multihost/multihost_test.sh in network namespaces.
name: office-multihost
stop_grace_s: 3
profile: "${FZM_DDS_PROFILE:-profiles/discovery-client.xml}"
env:
  # Required on every host: the parser refuses the file if they are unset.
  FZM_DDS_ADDRESS: "${FZM_DDS_ADDRESS}"
  FZM_DISCOVERY_SERVER: "${FZM_DISCOVERY_SERVER}"
processes:
  # Fast DDS's own Discovery Server: not an fzm service (no --profile, no
  # heartbeat). FZM_DISCOVERY_RESTART=never leaves a dead primary dead (the
  # failover test shows the backup carries discovery alone).
  - name: discovery
    host: a
    command: fastdds
    args: [discovery, -i, "0", -l, "${FZM_DISCOVERY_SERVER}", -p, "${FZM_DISCOVERY_PORT:-11811}"]
    service: false
    required: false
    restart: "${FZM_DISCOVERY_RESTART:-on-failure}"
  # The backup: every client announces itself to both servers, so each knows
  # every participant and either one alone completes discovery.
  - name: discovery-backup
    host: a
    command: fastdds
    args: [discovery, -i, "1", -l, "${FZM_DISCOVERY_SERVER}", -p, "${FZM_DISCOVERY_BACKUP_PORT:-11812}"]
    service: false
    required: false
    restart: on-failure
  - name: sim
    host: a
    command: fzm-sim
    # Step 0 waits for the scenario's lockstep participants (planner,
    # navigator) and for 3 readers of the state topics (planner, navigator,
    # logger), so the recording on host c starts at the beginning.
    args: [--scenario, "${FZM_SCENARIO:-scenarios/office/exp3.yaml}", --min-subscribers, "3",
           --summary, "${FZM_SUMMARY:-/tmp/fzm-office-summary.json}",
           --startup-timeout, "${FZM_SIM_STARTUP_TIMEOUT:-20}"]
    env: {FZM_IDENTITY: fzm-sim}
    working_dir: ..
  - name: planner
    host: b
    command: fzm-planner
    args: [--map, scenarios/office/map.yaml, --exit-on-clock-end, --log-level, "${FZM_PLANNER_LOG:-warn}"]
    env: {FZM_IDENTITY: fzm-planner}
    working_dir: ..
    required: false
    restart: {policy: on-failure, limit: 2, backoff_s: 0.5}
  - name: navigator
    host: b
    command: fzm-navigator
    # Under the planner: stuck is reported upward and replanned, no local escape.
    args: [--exit-on-clock-end, --escape, "off", --log-level, "${FZM_NAVIGATOR_LOG:-warn}"]
    env: {FZM_IDENTITY: fzm-navigator}
    working_dir: ..
    required: false
    restart: {policy: on-failure, limit: 2, backoff_s: 0.5}
  - name: logger
    host: c
    command: fzm-logger
    args: [-o, "${FZM_RECORD:-/tmp/fzm-office.db}", --label, office-multihost, --log-level,
           "${FZM_LOGGER_LOG:-warn}"]
    env: {FZM_IDENTITY: fzm-logger}
    working_dir: ..
    restart: {policy: on-failure, limit: 2, backoff_s: 0.5}
