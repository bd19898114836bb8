# rover::input: pure command sources the operator app drives (mission script,
# keyboard teleop state machine, Linux joystick decoding). No DDS: the app
# converts Command into BodyTwistCommand. raw_terminal.cpp and
# joystick_device.cpp are the only files touching the OS (termios, open/read).
add_library(rover_input
  src/command.cpp
  src/mission.cpp
  src/keyboard_teleop.cpp
  src/raw_terminal.cpp
  src/joystick.cpp
  src/joystick_device.cpp)
add_library(rover::input ALIAS rover_input)
target_include_directories(rover_input PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>")
target_link_libraries(rover_input PUBLIC rover::common rover::model)
rover_target_warnings(rover_input)

# rover_cc_test registers cases as "Suite.Name"; the team runs component tests
# with `ctest -R input_`, so this registers the same way with TEST_PREFIX.
# (If rover_cc_test grows a PREFIX argument, switch to it.)
if(ROVERLINK_BUILD_TESTS)
  add_executable(input_test
    test/mission_test.cpp
    test/keyboard_teleop_test.cpp
    test/joystick_test.cpp)
  target_link_libraries(input_test PRIVATE rover::input GTest::gtest GTest::gtest_main GTest::gmock)
  rover_target_warnings(input_test)
  gtest_discover_tests(input_test TEST_PREFIX input_ DISCOVERY_MODE PRE_TEST NO_PRETTY_VALUES
    PROPERTIES TIMEOUT 120)
endif()
