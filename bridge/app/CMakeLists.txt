# bridge/app: the rover-bridge executable (record, snapshot, play, info, recover, live, cut,
# filter, merge).
add_executable(rover_bridge src/main.cpp src/live.cpp src/file_tools.cpp src/record.cpp)
set_target_properties(rover_bridge PROPERTIES
  OUTPUT_NAME rover-bridge
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
target_link_libraries(rover_bridge PRIVATE
  rover::bridge_record rover::bridge_play rover::mcap rover::dds rover::dds_cli rover::common rover::cli_config
  rover::live rover::idl
  CLI11::CLI11)
rover_target_warnings(rover_bridge)
