# bridge/record: DDS -> MCAP recording without deserializing (topic filters, QoS as
# channel metadata, the recorder with its writer thread; the raw reader it subscribes
# with is rover::dds's).
#   rover::bridge_record   used by bridge/play and bridge/app
add_library(rover_bridge_record
  src/loss.cpp
  src/qos_metadata.cpp
  src/recorder.cpp
  src/recorder_dds.cpp
  src/recorder_file.cpp
  src/recorder_snapshot.cpp
  src/ros2_profile.cpp
  src/snapshot_buffer.cpp
  src/snapshot_triggers.cpp
  src/topic_filter.cpp)
add_library(rover::bridge_record ALIAS rover_bridge_record)
target_include_directories(rover_bridge_record PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>")
target_link_libraries(rover_bridge_record
  PUBLIC rover::mcap rover::dds fastrtps fastcdr
  PRIVATE rover::idl rover::schemas rover::common Threads::Threads)
rover_target_warnings(rover_bridge_record)

rover_cc_test(NAME bridge_record_unit
  SOURCES test/topic_filter_test.cpp test/qos_metadata_test.cpp test/ros2_profile_test.cpp
          test/loss_and_triggers_test.cpp
  LIBS rover::bridge_record rover::idl)

# Its own executable: the allocation counter replaces operator new for the whole binary.
rover_cc_test(NAME snapshot_buffer_test
  SOURCES test/snapshot_buffer_test.cpp
  LIBS rover::bridge_record rover::alloc_counter)

# The recorder on an in-process DDS pair (a fresh domain per run).
rover_cc_test(NAME bridge_recorder_test
  SOURCES test/recorder_test.cpp
  LIBS rover::bridge_record rover::dds rover::test_support
  LABELS dds)
