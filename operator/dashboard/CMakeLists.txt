# rover::dashboard: the pure traction dashboard renderer (state + description +
# history -> cv::Mat) and the PNG/JPEG/snapshot-name helpers. OpenCV core,
# imgproc and imgcodecs only; no DDS, no display, no files written.
add_library(rover_dashboard
  src/dashboard_input.cpp
  src/renderer.cpp
  src/panel_banner.cpp
  src/panel_side_view.cpp
  src/panel_prediction.cpp
  src/panel_sigma.cpp
  src/panel_twist.cpp
  src/panel_wheels.cpp
  src/panel_estimator.cpp
  src/panel_link.cpp
  src/raster.cpp
  src/glyphs.cpp
  src/snapshot.cpp)
add_library(rover::dashboard ALIAS rover_dashboard)
target_include_directories(rover_dashboard PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>")
target_link_libraries(rover_dashboard
  PUBLIC OpenCV::core rover::model
  PRIVATE OpenCV::imgproc OpenCV::imgcodecs)
rover_target_warnings(rover_dashboard)

# Registered like rover_cc_test, but with TEST_PREFIX so `ctest -R dashboard_`
# selects them (see operator/input/CMakeLists.txt).
if(ROVERLINK_BUILD_TESTS)
  add_executable(dashboard_test
    test/test_states.cpp
    test/renderer_test.cpp
    test/snapshot_test.cpp)
  target_link_libraries(dashboard_test PRIVATE rover::dashboard OpenCV::imgproc OpenCV::imgcodecs
    GTest::gtest GTest::gtest_main GTest::gmock)
  rover_target_warnings(dashboard_test)
  gtest_discover_tests(dashboard_test TEST_PREFIX dashboard_ DISCOVERY_MODE PRE_TEST
    NO_PRETTY_VALUES PROPERTIES TIMEOUT 120)

  # Writes one rendered frame of the sample state to a PNG, for looking at the
  # layout (`dashboard_sample out.png`); images are not committed.
  add_executable(dashboard_sample test/sample_main.cpp test/test_states.cpp)
  target_link_libraries(dashboard_sample PRIVATE rover::dashboard)
  rover_target_warnings(dashboard_sample)
endif()

rover_cc_benchmark(NAME dashboard_bench
  SOURCES bench/dashboard_bench.cpp test/test_states.cpp
  LIBS rover::dashboard)

# Steady-state rendering does not allocate: its own executable, because the
# counter replaces the global operator new with a counting one.
rover_cc_test(NAME dashboard_alloc_test
  SOURCES test/alloc_test.cpp test/test_states.cpp
  LIBS rover::dashboard rover::alloc_counter)
