# rover::control: command validation, arbitration, limits, watchdog and e-stop
# latch. Pure (Eigen + the injected clock of rover::common).
add_library(rover_control
  src/controller.cpp
  src/limits.cpp
  src/wheel_shaper.cpp)
add_library(rover::control ALIAS rover_control)
target_include_directories(rover_control PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>")
target_link_libraries(rover_control PUBLIC Eigen3::Eigen rover::common rover::model)
rover_target_warnings(rover_control)

rover_cc_test(NAME control_test
  SOURCES test/controller_test.cpp test/limits_test.cpp test/cmd_vel_stamped_test.cpp test/wheel_shaper_test.cpp
  LIBS rover::control)
