# rover::hw: the plant contract on its own (header only): the sensor frame a plant
# delivers, the Plant interface the control loop drives, and its Health. The simulator
# (rover::sim's SimPlant) and the DDS drivers' plant (vehicle/app) are adapters of it;
# the estimator consumes its SensorFrame.
add_library(rover_hw INTERFACE)
add_library(rover::hw ALIAS rover_hw)
target_include_directories(rover_hw INTERFACE
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>")
target_link_libraries(rover_hw INTERFACE rover::model_geometry rover::common Eigen3::Eigen)

# rover::hw_wire: the plant contract on the wire (rt/rover/sensors, rt/rover/wheel_cmd):
# conversions between rover::hw's types and the IDL's, shared by the vehicle's DDS
# plant, rover-sim and drivers (docs/DRIVERS.md).
add_library(rover_hw_wire src/wire.cpp)
add_library(rover::hw_wire ALIAS rover_hw_wire)
target_include_directories(rover_hw_wire PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>")
target_link_libraries(rover_hw_wire PUBLIC rover::hw rover::idl)
rover_target_warnings(rover_hw_wire)

# The driver contract in roverlink's package (cmake/RoverInstall.cmake, docs/DRIVERS.md).
rover_install_targets(rover_hw rover_hw_wire)
rover_install_headers(include)

rover_cc_test(NAME hw_wire_test
  SOURCES test/wire_test.cpp
  LIBS rover::hw_wire)
