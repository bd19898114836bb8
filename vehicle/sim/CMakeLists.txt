# rover::sim: terrain courses and the quasi-static kinematic plant (pure, no DDS),
# SimPlant, the simulator as an adapter of the plant contract (rover::hw), and what
# rover-sim puts around it as a driver: the motors (Drivetrain) and a misbehaving
# driver's frame stream (FrameFaults).
add_library(rover_sim
  src/terrain.cpp
  src/simulator.cpp
  src/imu_model.cpp
  src/sim_plant.cpp
  src/gamma_error.cpp
  src/drivetrain.cpp
  src/frame_faults.cpp)
add_library(rover::sim ALIAS rover_sim)
target_include_directories(rover_sim PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>")
target_link_libraries(rover_sim PUBLIC rover::hw rover::model_geometry rover::common Eigen3::Eigen
  PRIVATE rover::model)
rover_target_warnings(rover_sim)

rover_cc_test(NAME sim_test
  SOURCES test/terrain_test.cpp test/simulator_test.cpp test/gamma_error_test.cpp test/imu_model_test.cpp
  LIBS rover::sim)

rover_cc_test(NAME sim_driver_parts_test
  SOURCES test/drivetrain_test.cpp test/frame_faults_test.cpp
  LIBS rover::sim)
# An executable of its own: it replaces the global allocator (tests/support).
rover_cc_test(NAME sim_driver_parts_alloc_test
  SOURCES test/driver_parts_alloc_test.cpp
  LIBS rover::sim rover::alloc_counter)

# rover::sim_wire: the simulator's truth and course as the IDL types of
# rt/rover/sim/truth and rt/rover/sim/terrain (rover-sim, the vehicle).
add_library(rover_sim_wire src/sim_wire.cpp)
add_library(rover::sim_wire ALIAS rover_sim_wire)
target_link_libraries(rover_sim_wire PUBLIC rover::sim rover::idl)
rover_target_warnings(rover_sim_wire)

rover_cc_test(NAME sim_wire_test
  SOURCES test/sim_wire_test.cpp
  LIBS rover::sim_wire)

rover_cc_benchmark(NAME sim_bench
  SOURCES bench/sim_bench.cpp
  LIBS rover::sim)

# The loop with the kineto-static model: the simulator checks the model.
rover_cc_test(NAME sim_loop_test
  SOURCES test/loop_test.cpp
  LIBS rover::sim rover::model)

# rover-sim: the simulator as its own process behind the driver contract (docs/SIM.md).
add_subdirectory(app)
