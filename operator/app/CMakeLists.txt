# rover-operator: the operator process.
#   rover::operator_core     config, command seq/stamp rules, e-stop sequencing, link
#                            health, render schedule (pure: no DDS, no OpenCV)
#   rover::operator_convert  wire types <-> dashboard input / outgoing commands, and
#                            the e-stop output over a write function (the generated
#                            data types only, no DDS entities)
#   rover-operator           the executable: DDS endpoints, command loop, render thread
add_library(rover_operator_core
  src/config.cpp
  src/commands.cpp
  src/link_health.cpp
  src/render_schedule.cpp
  src/vehicle_directory.cpp)
add_library(rover::operator_core ALIAS rover_operator_core)
target_include_directories(rover_operator_core PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>")
target_link_libraries(rover_operator_core
  PUBLIC rover::input
  PRIVATE rover::toml_config fmt::fmt)
rover_target_warnings(rover_operator_core)

add_library(rover_operator_convert src/convert.cpp src/estop_output.cpp)
add_library(rover::operator_convert ALIAS rover_operator_convert)
target_link_libraries(rover_operator_convert
  PUBLIC rover::operator_core rover::dashboard rover::idl rover::common
  PRIVATE fmt::fmt)
rover_target_warnings(rover_operator_convert)

add_executable(rover_operator
  src/main.cpp
  src/options.cpp
  src/command_sources.cpp
  src/subscriptions.cpp
  src/dashboard_output.cpp
  src/run.cpp
  src/estop_once.cpp
  src/list_vehicles.cpp)
set_target_properties(rover_operator PROPERTIES OUTPUT_NAME rover-operator
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
target_link_libraries(rover_operator PRIVATE
  rover::operator_convert rover::dds rover::dds_cli OpenCV::videoio)
rover_target_warnings(rover_operator)

rover_cc_test(NAME operator_core_test
  SOURCES test/config_test.cpp test/commands_test.cpp test/link_health_test.cpp
          test/render_schedule_test.cpp test/convert_test.cpp
          test/estop_output_test.cpp test/vehicle_directory_test.cpp
  LIBS rover::operator_convert rover::common rover::status_testing)
if(TARGET operator_core_test)  # absent with ROVERLINK_BUILD_TESTS=OFF
  target_compile_definitions(operator_core_test PRIVATE ROVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# The app path of one frame: wire state -> FromIdl -> render -> PNG / JPEG.
rover_cc_benchmark(NAME operator_bench
  SOURCES bench/operator_bench.cpp
  LIBS rover::operator_convert)
