# common/: libraries every service shares. Each folder is one library:
#   contract/ the topic catalogue as plain data: names, types, QoS specs (no DDS)
#   dds/      participant factory, the catalogue bound to the generated types, typed readers/writers
#   app/      the process skeleton (options, signals, heartbeat, lifecycle)
#   process/  child processes with process groups (launcher, test harness)
#   fuzzy/    the fuzzy inference engine (no DDS)
#   config/   ConfigError (file:line: field: problem), YAML reading, ParamTable:
#             parameters declared once (no DDS)
#   geometry/ shared 2-D geometry (no DDS)
#   figures/  figures of runs in world coordinates (Cairo, no DDS)
#   lockstep/ the participant side of the lockstep protocol: stamps, manifests, held inputs (no DDS)
#   conform/  the conformance kit: a role's contract as clauses, `fzm conform` (DDS)
#   security/ DDS Security: roles' allow-lists, governance/permissions, `fzm security` (no DDS; openssl)
foreach(sub config geometry contract lockstep fuzzy dds process app figures conform security)
  add_subdirectory(${sub})
endforeach()
