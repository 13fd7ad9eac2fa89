# fzm-sim: world and sensor simulator. core/ is the library (no DDS),
# dds/ the node, main.cpp the thin process. (`fzm run` is services/cli/run.)
foreach(sub core dds)
  add_subdirectory(${sub})
endforeach()
fzm_executable(fzm-sim SOURCES main.cpp LIBS fzm_sim_node)
