# tests/: one folder per area. Labels: unit (no DDS), integration (DDS
# between processes), system (whole scenarios through fzm-sim).
foreach(sub harness install dds app process launcher fuzzy figures sim arm navigator planner logger cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
