# One folder per service, each {include/, src/core/, src/dds/, main.cpp}.
foreach(sub arm_controller local_navigator topological_planner logger)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
