# bridge/live: the Foxglove WebSocket server of `rover-bridge live` (docs/LIVE.md).
#   rover::live_protocol  pure: protocol messages and client-publish conversion (no sockets, no DDS)
#   rover::live           the websocketpp server, its feed from the recorder and the DDS
#                         side of live: client publishes (DdsPublishSink), the 3D scene
#                         publisher (ScenePublisher, over the pure rover::scene)
find_package(OpenSSL REQUIRED)
find_package(Threads REQUIRED)

add_library(rover_live_protocol
  src/protocol.cpp
  src/client_publish.cpp)
add_library(rover::live_protocol ALIAS rover_live_protocol)
target_include_directories(rover_live_protocol PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>")
target_link_libraries(rover_live_protocol
  PUBLIC rover::idl rover::common
  PRIVATE rover::topics nlohmann_json::nlohmann_json)
rover_target_warnings(rover_live_protocol)

add_library(rover_live
  src/access.cpp
  src/dds_publish_sink.cpp
  src/recorder_feed.cpp
  src/scene_publisher.cpp
  src/server.cpp)
add_library(rover::live ALIAS rover_live)
target_include_directories(rover_live PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>")
target_link_libraries(rover_live
  PUBLIC rover::live_protocol rover::bridge_record rover::dds rover::scene
  PRIVATE rover::schemas rover::common OpenSSL::SSL OpenSSL::Crypto Threads::Threads)
rover_target_warnings(rover_live)

rover_cc_test(NAME live_unit
  SOURCES test/protocol_test.cpp test/client_publish_test.cpp
  LIBS rover::live_protocol nlohmann_json::nlohmann_json)
# Server::Start's refusals (options, TLS files, a port in use) and the handshake's
# access checks (a websocketpp client) on 127.0.0.1 only.
rover_cc_test(NAME live_server_unit
  SOURCES test/server_test.cpp test/access_test.cpp
  LIBS rover::live)
# asio's scheduler trips -Wnull-dereference after inlining (a false positive inside
# the system headers, reported at our call site); keep the warning everywhere else.
set_source_files_properties(src/server.cpp test/access_test.cpp PROPERTIES COMPILE_OPTIONS "-Wno-null-dereference")
