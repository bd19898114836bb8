# bridge/record: DDS -> MCAP recording without deserializing (raw type support,
# topic filters, QoS as channel metadata, the recorder with its writer thread).
#   rover::bridge_record   used by bridge/play and bridge/app
add_library(rover_bridge_record
  src/known_types.cpp
  src/qos_metadata.cpp
  src/raw_type.cpp
  src/recorder.cpp
  src/topic_filter.cpp)
add_library(rover::bridge_record ALIAS rover_bridge_record)
target_include_directories(rover_bridge_record PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>")
target_link_libraries(rover_bridge_record
  PUBLIC rover::mcap rover::dds fastrtps fastcdr
  PRIVATE rover::idl rover::schemas rover::common Threads::Threads)
rover_target_warnings(rover_bridge_record)

# rover_bridge_test(NAME .. SOURCES .. LIBS .. [LABELS ..] [TIMEOUT s]): a GoogleTest
# executable whose CTest names are prefixed "bridge_<name>." so `ctest -R bridge_`
# selects every bridge test (rover_cc_test has no prefix option). Also used by
# tests/bridge (CMake functions are global once defined; bridge/ is added first).
function(rover_bridge_test)
  if(NOT ROVERLINK_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main GTest::gmock)
  rover_target_warnings(${T_NAME})
  gtest_discover_tests(${T_NAME} TEST_PREFIX "${T_NAME}." DISCOVERY_MODE PRE_TEST
    PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT})
endfunction()

rover_bridge_test(NAME bridge_record_unit
  SOURCES test/topic_filter_test.cpp test/qos_metadata_test.cpp
  LIBS rover::bridge_record)
