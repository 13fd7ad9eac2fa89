# tests/: one folder per area. Labels: unit (no DDS), integration (DDS
# between processes), system (whole scenarios through fzm-sim), architecture
# (the layering rules of docs/architecture.md), determinism (issue 14: every
# lockstep run of a scenario bit-identical, under load; tests/determinism),
# faults (issue 15: processes SIGKILLed mid-run in real time; tests/faults),
# multihost (issue 17: the system across network namespaces; tests/multihost),
# security (issue 17: DDS Security, the intrusion tests; tests/security).
foreach(sub harness install architecture app config geometry contract lockstep dds process launcher fuzzy figures sim arm navigator planner logger foxglove determinism faults conform multihost security)
  add_subdirectory(${sub})
endforeach()
