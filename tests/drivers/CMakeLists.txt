# The reference driver (drivers/reference, docs/DRIVERS.md): its watchdog alone and
# the process on a private domain.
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
