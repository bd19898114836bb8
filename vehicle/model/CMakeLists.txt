# rover::model_geometry: mechanism geometry and configuration (data only).
add_library(rover_model_geometry INTERFACE)
add_library(rover::model_geometry ALIAS rover_model_geometry)
target_include_directories(rover_model_geometry INTERFACE
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>")
target_link_libraries(rover_model_geometry INTERFACE Eigen3::Eigen)
