# The reference driver (drivers/reference, docs/DRIVERS.md): its watchdog alone, the
# process on a private domain, the process as the vehicle's plant, and the whole
# out-of-tree path through roverlink's installed package.
set(ROVER_REFERENCE_DRIVER_SRC "${PROJECT_SOURCE_DIR}/drivers/reference/src")

rover_cc_test(NAME reference_driver_watchdog_test
  SOURCES watchdog_test.cpp
  LIBS rover::hw_wire rover::common)
if(TARGET reference_driver_watchdog_test)
  target_include_directories(reference_driver_watchdog_test PRIVATE "${ROVER_REFERENCE_DRIVER_SRC}")
endif()

# The driver process as the vehicle meets it: frames on rt/rover/sensors, setpoints on
# rt/rover/wheel_cmd. Not a rover_stack_test: no vehicle is started, so none is built;
# the lock still keeps it off the cores of the other multi-process tests.
rover_cc_test(NAME reference_driver_test
  SOURCES reference_driver_test.cpp
  LIBS rover::dds rover::hw_wire rover::test_support
  LABELS integration
  TIMEOUT 120
  RESOURCE_LOCK rover_stack)
if(TARGET reference_driver_test)
  target_compile_definitions(reference_driver_test PRIVATE
    ROVER_REFERENCE_DRIVER_BIN="$<TARGET_FILE:rover_reference_driver>")
  add_dependencies(reference_driver_test rover_reference_driver)
endif()

# The reference driver as rover-vehicle's plant (--plant dds), with the test commander.
rover_stack_test(NAME reference_driver_vehicle_test
  SOURCES reference_driver_vehicle_test.cpp
  LIBS rover::dds rover::hw_wire rover::test_support
  TIMEOUT 180
  USES rover_reference_driver rover_test_commander)

# cmake --install of this build into a scratch prefix, then drivers/reference configured,
# built and run (--help) as an out-of-tree project that sees only that prefix. Label slow
# (a configure and a compile against the DDS headers: about a minute here). Not in a
# sanitizer build: its installed libraries need the sanitizer runtime, which an
# out-of-tree project does not link.
if(ROVERLINK_BUILD_TESTS AND ROVERLINK_SANITIZE STREQUAL "")
  add_test(NAME install_test
    COMMAND "${CMAKE_COMMAND}"
            -DBUILD_DIR=${CMAKE_BINARY_DIR}
            -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DGENERATOR=${CMAKE_GENERATOR}
            -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
            -P "${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake")
  set_tests_properties(install_test PROPERTIES LABELS slow TIMEOUT 600 RESOURCE_LOCK rover_stack)
endif()
