# rover-operator with a real rover-vehicle, each a separate process on a private
# DDS domain (tests/support/process.hpp); a stack test (rover_stack_test,
# cmake/RoverTesting.cmake: label integration, the rover_stack lock so that real-time
# loops never share the two cores with another stack test).
rover_stack_test(NAME operator_stack_test
  SOURCES operator_stack_test.cpp
  LIBS rover::dds rover::test_support OpenCV::imgcodecs OpenCV::videoio OpenCV::core
  TIMEOUT 180
  USES rover_operator)
