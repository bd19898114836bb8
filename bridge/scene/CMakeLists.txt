# bridge/scene: the rover as a Foxglove 3D scene (pure: no DDS, no clocks).
#   rover::scene   used by rover-bridge's scene publisher (live::ScenePublisher, bridge/live)
add_library(rover_scene src/scene.cpp src/prediction_scene.cpp)
add_library(rover::scene ALIAS rover_scene)
target_include_directories(rover_scene PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>")
target_link_libraries(rover_scene PUBLIC rover::idl rover::model_geometry PRIVATE rover::model)
rover_target_warnings(rover_scene)

rover_cc_test(NAME scene_test
  SOURCES test/scene_test.cpp
  LIBS rover::scene rover::model)
