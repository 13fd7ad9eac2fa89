# The system across "hosts" (issue 17): Linux network namespaces on a bridge
# in a namespace of its own, so nothing touches this machine's interfaces;
# each namespace runs its own `fzm launch --host X deploy/office-multihost.yaml`.
# Skipped (exit 77, with the reason) where namespaces cannot be made.
set(multihost_script ${CMAKE_CURRENT_SOURCE_DIR}/multihost_test.sh)
set(multihost_args ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR})
add_test(NAME multihost.exp3_discovery_server COMMAND ${multihost_script} ${multihost_args})
# ...and every host dropping 5 % of the packets it sends: the same hash (the
# rate against the lossless run is measured by bench/multihost/loss_ratio.sh).
add_test(NAME multihost.exp3_discovery_server_5pct_loss COMMAND ${multihost_script} ${multihost_args} 0.05)
# ...and the primary Discovery Server killed before hosts b and c start:
# discovery through the backup alone, the same hash.
add_test(NAME multihost.exp3_discovery_server_failover
  COMMAND ${multihost_script} ${multihost_args} 0 failover)
# ...and the primary killed after hosts a and b discovered each other through
# both servers: the late participants on host c (the logger, which fzm-sim
# awaits, and fzm status) find everyone through the backup alone.
add_test(NAME multihost.exp3_discovery_server_failover_late
  COMMAND ${multihost_script} ${multihost_args} 0 failover-late)
# ...and secured (DDS Security on every process, multicast discovery; the
# capture on the bridge must hold none of the plain run's plain strings).
add_test(NAME multihost.exp3_secure COMMAND ${multihost_script} ${multihost_args} 0 secure)
# ...and with the LAN profile (multicast discovery on each host's eth0; the
# file's servers run and carry nothing).
add_test(NAME multihost.exp3_lan_multicast COMMAND ${multihost_script} ${multihost_args})
set_tests_properties(multihost.exp3_lan_multicast PROPERTIES
  ENVIRONMENT MULTIHOST_PROFILE=${PROJECT_SOURCE_DIR}/deploy/profiles/lan.xml)
# One at a time: each runs seven processes on this machine's two cores.
set_tests_properties(multihost.exp3_discovery_server multihost.exp3_discovery_server_5pct_loss
  multihost.exp3_discovery_server_failover multihost.exp3_discovery_server_failover_late
  multihost.exp3_secure multihost.exp3_lan_multicast PROPERTIES
  LABELS multihost TIMEOUT 300 SKIP_RETURN_CODE 77 RESOURCE_LOCK multihost)
# Secured, a run where Fast DDS 2.9.1 left a pair unmatched is made again
# (at most three runs, each such run ends within about 75 s).
set_tests_properties(multihost.exp3_secure PROPERTIES TIMEOUT 420)
# Real time at 20 Hz with 5 % loss on every link: the share of steps the
# navigator answered within their step (two systems of 400 steps at once, ~30 s).
add_test(NAME multihost.realtime_20hz_5pct_loss
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/realtime_loss_test.sh ${multihost_args})
set_tests_properties(multihost.realtime_20hz_5pct_loss PROPERTIES
  LABELS multihost TIMEOUT 200 SKIP_RETURN_CODE 77 RESOURCE_LOCK multihost)
