# One folder per service; folder = namespace = binary (docs/architecture.md):
#   arm/        fzm::arm        fzm-arm
#   navigator/  fzm::navigator  fzm-navigator
#   planner/    fzm::planner    fzm-planner (libraries map, topological, geometric)
#   logger/     fzm::logger     fzm-logger
#   cli/        (the `fzm` command, added last from the top level)
# Inside a service, core/ holds the logic (no DDS) and dds/ the DDS edge, each
# a target with its own include root.
foreach(sub arm navigator planner logger)
  add_subdirectory(${sub})
endforeach()
