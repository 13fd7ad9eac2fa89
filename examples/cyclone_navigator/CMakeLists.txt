# cyclone-navigator: an fzm-navigator replacement on Cyclone DDS's C API.
# Types: Cyclone's idlc on the project's own IDL files, generated into the
# build tree at build time. `-x final`: Fast DDS 2.9 reads only final
# (XCDR1) types; idlc's default extensibility may become appendable (XCDR2).
set(idl_dir ${PROJECT_SOURCE_DIR}/idl)
idlc_generate(TARGET fzm_cyclone_idl
  FILES ${idl_dir}/common.idl ${idl_dir}/mobile.idl ${idl_dir}/sim.idl ${idl_dir}/system.idl
        ${idl_dir}/description.idl
  INCLUDES ${idl_dir}
  DEFAULT_EXTENSIBILITY final)

# The generated C, in a library of its own (C, without the project's C++
# warnings); its headers as system headers.
add_library(fzm_cyclone_msgs STATIC)
target_link_libraries(fzm_cyclone_msgs PRIVATE fzm_cyclone_idl PUBLIC CycloneDDS::ddsc)
target_include_directories(fzm_cyclone_msgs SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})

add_executable(cyclone-navigator main.cpp)
fzm_executable_defaults(cyclone-navigator)
target_link_libraries(cyclone-navigator PRIVATE fzm_cyclone_msgs)
# The loopback configuration beside this file, used unless CYCLONEDDS_URI is set.
target_compile_definitions(cyclone-navigator PRIVATE
  FZM_CYCLONE_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/cyclonedds.xml")

if(FZM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
