# rover::ros: the vehicle as ROS 2 tools see it (docs/ROS2.md). Pure: the robot's
# kinematic tree (URDF text, TF transforms, joint states) from the model's geometry and
# the estimate, dead-reckoning odometry with its covariance, and the diagnostics
# levels. No DDS: vehicle/app converts these to the ROS 2 wire types.
add_library(rover_ros
  src/robot_tree.cpp
  src/odometry.cpp
  src/diagnostics.cpp)
add_library(rover::ros ALIAS rover_ros)
target_include_directories(rover_ros PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>")
target_link_libraries(rover_ros PUBLIC rover::model rover::estimator Eigen3::Eigen)
rover_target_warnings(rover_ros)

rover_cc_test(NAME ros_outputs_test
  SOURCES test/robot_tree_test.cpp test/odometry_test.cpp test/diagnostics_test.cpp
  LIBS rover::ros)
