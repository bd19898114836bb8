# rover_idl_library(<target> IDL <file.idl...>)
# Runs fastddsgen at build time into the build tree (generated code is never
# committed) and builds the generated types into a static library. The IDL text
# is also embedded (rover_idl_schemas()) so the recorder can write it as the
# MCAP omgidl schema of each type.
#
# Installed (roverlink's package, cmake/RoverInstall.cmake): the library and its
# generated headers, into include/rover/idl/generated (the generated headers include
# each other by bare name, so they stay together in one directory of their own).
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)
include(GNUInstallDirs)
set(ROVER_IDL_INSTALL_INCLUDEDIR "${CMAKE_INSTALL_INCLUDEDIR}/rover/idl/generated")

function(rover_idl_library target)
  cmake_parse_arguments(I "" "" "IDL" ${ARGN})
  set(out_dir "${CMAKE_CURRENT_BINARY_DIR}/generated")
  file(MAKE_DIRECTORY "${out_dir}")
  set(sources "")
  set(headers "")
  set(embedded_decls "")
  set(embedded_entries "")
  foreach(idl IN LISTS I_IDL)
    get_filename_component(idl_abs "${idl}" ABSOLUTE)
    get_filename_component(base "${idl}" NAME_WE)
    set(gen
      "${out_dir}/${base}.h" "${out_dir}/${base}.cxx"
      "${out_dir}/${base}PubSubTypes.h" "${out_dir}/${base}PubSubTypes.cxx")
    # Generated into a scratch directory first: fastddsgen also regenerates the files
    # an IDL includes, and two commands must not rewrite the same output.
    set(scratch "${out_dir}/.${base}")
    add_custom_command(
      OUTPUT ${gen}
      COMMAND "${CMAKE_COMMAND}" -E make_directory "${scratch}"
      COMMAND "${FASTDDSGEN_EXECUTABLE}" -replace -d "${scratch}" "${idl_abs}"
      COMMAND "${CMAKE_COMMAND}" -E copy_if_different
              "${scratch}/${base}.h" "${scratch}/${base}.cxx"
              "${scratch}/${base}PubSubTypes.h" "${scratch}/${base}PubSubTypes.cxx" "${out_dir}"
      DEPENDS ${I_IDL}
      COMMENT "fastddsgen ${base}.idl"
      VERBATIM)
    list(APPEND sources "${out_dir}/${base}.cxx" "${out_dir}/${base}PubSubTypes.cxx")
    list(APPEND headers "${out_dir}/${base}.h" "${out_dir}/${base}PubSubTypes.h")
  endforeach()
  add_library(${target} STATIC ${sources})
  # SYSTEM: our warning flags do not apply to generated headers included by our code.
  target_include_directories(${target} SYSTEM PUBLIC "$<BUILD_INTERFACE:${out_dir}>")
  # Not SYSTEM here: CMake would export that list without the install prefix, and an
  # imported target's include directories are system includes for its users anyway.
  target_include_directories(${target} INTERFACE "$<INSTALL_INTERFACE:${ROVER_IDL_INSTALL_INCLUDEDIR}>")
  target_link_libraries(${target} PUBLIC fastcdr fastrtps)
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  install(FILES ${headers} DESTINATION "${ROVER_IDL_INSTALL_INCLUDEDIR}")
endfunction()
