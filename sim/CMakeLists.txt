# fzm-sim: world and sensor simulator. core/ is the library (no DDS),
# dds/ the node, cli/ `fzm run`, main.cpp the thin process.
foreach(sub core dds cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  fzm_executable(fzm-sim SOURCES main.cpp LIBS fzm_sim_node)
endif()
