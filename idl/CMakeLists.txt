# The wire contract every process shares.
#   rover::idl      fastddsgen-generated types (build tree only, never committed)
#   rover::schemas  the same IDL text embedded, for MCAP omgidl schemas (no DDS)
#   rover::topics   topic names and QoS descriptions, in one place (no DDS)
#   rover::dds      the small Fast DDS layer: participant profiles, QoS mapping, typed
#                   writer/reader, raw (serialized-payload) type support, writer and reader
set(ROVER_IDL_FILES
  "${CMAKE_CURRENT_SOURCE_DIR}/msg/geometry_msgs.idl"
  "${CMAKE_CURRENT_SOURCE_DIR}/msg/rover_msgs.idl"
  "${CMAKE_CURRENT_SOURCE_DIR}/msg/foxglove_msgs.idl"
  "${CMAKE_CURRENT_SOURCE_DIR}/msg/ros2_msgs.idl")

rover_idl_library(rover_idl IDL ${ROVER_IDL_FILES})
add_library(rover::idl ALIAS rover_idl)

# Embed each IDL file's text into a C++ source at configure time; re-configure when
# an IDL file changes.
set(ROVER_EMBEDDED_IDL "")
foreach(idl IN LISTS ROVER_IDL_FILES)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${idl}")
  file(READ "${idl}" text)
  # MCAP schemas are self-contained: inline each `#include "x.idl"` (one level, the
  # contract's files include only files without includes).
  string(REGEX MATCHALL "#include \"[^\"]+\"" includes "${text}")
  foreach(inc IN LISTS includes)
    string(REGEX REPLACE "#include \"([^\"]+)\"" "\\1" inc_file "${inc}")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/msg/${inc_file}")
    file(READ "${CMAKE_CURRENT_SOURCE_DIR}/msg/${inc_file}" inc_text)
    string(REPLACE "${inc}" "${inc_text}" text "${text}")
  endforeach()
  get_filename_component(base "${idl}" NAME)
  string(APPEND ROVER_EMBEDDED_IDL "    {\"${base}\", R\"rover_idl(${text})rover_idl\"},\n")
endforeach()
configure_file(src/embedded_idl.cpp.in "${CMAKE_CURRENT_BINARY_DIR}/embedded_idl.cpp" @ONLY)

add_library(rover_schemas
  src/schemas.cpp
  "${CMAKE_CURRENT_BINARY_DIR}/embedded_idl.cpp")
add_library(rover::schemas ALIAS rover_schemas)
target_include_directories(rover_schemas PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>")
rover_target_warnings(rover_schemas)

add_library(rover_topics INTERFACE)
add_library(rover::topics ALIAS rover_topics)
target_include_directories(rover_topics INTERFACE "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>")

add_library(rover_dds
  src/discovery.cpp
  src/endpoint.cpp
  src/known_types.cpp
  src/participant.cpp
  src/qos.cpp
  src/raw_reader.cpp
  src/raw_type.cpp
  src/raw_writer.cpp
  src/security.cpp
  src/server_watch.cpp)
add_library(rover::dds ALIAS rover_dds)
target_include_directories(rover_dds PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>")
target_link_libraries(rover_dds PUBLIC rover::idl rover::topics rover::common fastrtps fastcdr
  PRIVATE rover::security)
rover_target_warnings(rover_dds)

# Shared DDS command-line options (header-only, CLI11).
add_library(rover_dds_cli INTERFACE)
add_library(rover::dds_cli ALIAS rover_dds_cli)
target_link_libraries(rover_dds_cli INTERFACE rover::dds rover::cli_config CLI11::CLI11)

# In roverlink's package (cmake/RoverInstall.cmake); rover_idl_library installs the
# generated headers.
rover_install_targets(rover_idl rover_schemas rover_topics rover_dds rover_dds_cli)
rover_install_headers(include)

rover_cc_test(NAME idl_test
  SOURCES test/cdr_roundtrip_test.cpp test/schemas_test.cpp test/topics_test.cpp test/qos_test.cpp test/raw_type_test.cpp
    test/security_options_test.cpp test/discovery_test.cpp test/raw_reader_test.cpp
  LIBS rover::idl rover::schemas rover::topics rover::dds)
