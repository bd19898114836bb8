# rover::hw: the plant contract on its own (header only): the sensor frame a plant
# delivers, the Plant interface the control loop drives, and its Health. The simulator
# (rover::sim's SimPlant) and the DDS drivers' plant (vehicle/app) are adapters of it;
# the estimator consumes its SensorFrame.
add_library(rover_hw INTERFACE)
add_library(rover::hw ALIAS rover_hw)
target_include_directories(rover_hw INTERFACE
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>")
target_link_libraries(rover_hw INTERFACE rover::model_geometry Eigen3::Eigen)
