# tests/: one folder per area. Labels: unit (no DDS), integration (DDS
# between processes), system (whole scenarios through fzm-sim), architecture
# (the layering rules of docs/architecture.md).
foreach(sub harness install architecture config geometry contract lockstep dds process launcher fuzzy figures sim arm navigator planner logger)
  add_subdirectory(${sub})
endforeach()
