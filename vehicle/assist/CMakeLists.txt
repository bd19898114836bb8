# rover::assist: operator assistance (docs/ASSIST.md): the terrain memory traced from the
# estimate, the margin predictor and the tip-over stability measure. Pure: Eigen and the
# kineto-static model, no DDS, no clock, no allocation per update.
add_library(rover_assist
  src/terrain_memory.cpp
  src/stability.cpp
  src/predictor.cpp
  src/warnings.cpp
  src/speed_assist.cpp)
add_library(rover::assist ALIAS rover_assist)
target_include_directories(rover_assist PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>")
target_link_libraries(rover_assist PUBLIC rover::model Eigen3::Eigen)
rover_target_warnings(rover_assist)
if(CMAKE_BUILD_TYPE MATCHES "Rel")
  target_compile_options(rover_assist PRIVATE -O3)
endif()

# The memory, the measure and the predictor on their own, and the predictor against the
# simulator's truth (a plant driven at its no-slip rates, the memory fed the truth).
rover_cc_test(NAME assist_test
  SOURCES test/terrain_memory_test.cpp test/stability_test.cpp test/predictor_test.cpp test/warnings_test.cpp
    test/speed_assist_test.cpp
    test/support/prediction_scorer.cpp
  LIBS rover::assist rover::sim)

rover_cc_benchmark(NAME predictor_bench
  SOURCES bench/predictor_bench.cpp
  LIBS rover::assist rover::sim)
if(TARGET assist_test)
  target_include_directories(assist_test PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/test/support")
endif()

# The same on the vehicle's own estimate in closed loop (the estimator's harness, the
# vehicle core's Assistance): the acceptance figures of docs/ASSIST.md.
rover_cc_test(NAME assist_closed_loop_test
  SOURCES test/assist_closed_loop_test.cpp test/support/prediction_scorer.cpp
  LIBS rover::estimator_closed_loop rover::vehicle_core rover::sim rover::assist
  TIMEOUT 300)
if(TARGET assist_closed_loop_test)
  target_include_directories(assist_closed_loop_test PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/test/support")
  target_compile_definitions(assist_closed_loop_test PRIVATE ROVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
