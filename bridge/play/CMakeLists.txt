# bridge/play: MCAP -> DDS playback with the recorded timing, type names and QoS.
#   rover::bridge_play   used by bridge/app
add_library(rover_bridge_play src/player.cpp)
add_library(rover::bridge_play ALIAS rover_bridge_play)
target_include_directories(rover_bridge_play PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>")
target_link_libraries(rover_bridge_play
  PUBLIC rover::bridge_record rover::mcap rover::dds
  PRIVATE rover::common)
rover_target_warnings(rover_bridge_play)
