# fzm-navigator: the mobile local navigator (chapter §4.1-4.2).
#   core/  fzm_navigator_core  no DDS: scan reduction, the two fuzzy
#                              controllers, behaviours (fuzzy seek, escapes),
#                              stuck detection, parameters
#   dds/   fzm_navigator_node  the DDS edge: keyed topics in, commands and status out
add_subdirectory(core)
add_subdirectory(dds)
fzm_executable(fzm-navigator SOURCES main.cpp LIBS fzm_navigator_node)
