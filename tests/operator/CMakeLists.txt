# rover-operator with a real rover-vehicle, each a separate process on a private
# DDS domain (tests/support/process.hpp). RESOURCE_LOCK rover_stack: real-time
# loops must not share the two cores with another stack test.
rover_cc_test(NAME operator_stack_test
  SOURCES operator_stack_test.cpp
  LIBS rover::dds rover::test_support OpenCV::imgcodecs OpenCV::videoio OpenCV::core
  LABELS integration
  TIMEOUT 180
  RESOURCE_LOCK rover_stack)
target_compile_definitions(operator_stack_test PRIVATE
  ROVER_VEHICLE_BIN="$<TARGET_FILE:rover_vehicle>"
  ROVER_OPERATOR_BIN="$<TARGET_FILE:rover_operator>"
  ROVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(operator_stack_test rover_vehicle rover_operator)
