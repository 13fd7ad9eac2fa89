# fzm-sim: world and sensor simulator. core/ is the library (no DDS),
# dds/ the node, cli/ `fzm run`, main.cpp the thin process.
foreach(sub core dds cli)
  add_subdirectory(${sub})
endforeach()
fzm_executable(fzm-sim SOURCES main.cpp LIBS fzm_sim_node)
