# Examples built against other libraries than the project's own. Each is
# built only when what it needs is installed (deploy/setup.sh installs it).

# A navigator on Cyclone DDS: the second DDS implementation in CI (issue 16).
find_package(CycloneDDS QUIET)
find_program(FZM_IDLC idlc)
if(CycloneDDS_FOUND AND FZM_IDLC)
  add_subdirectory(cyclone_navigator)
else()
  message(STATUS "examples/cyclone_navigator not built: Cyclone DDS (cyclonedds-dev) or its idlc "
                 "(cyclonedds-tools) not found; deploy/setup.sh installs both")
endif()
