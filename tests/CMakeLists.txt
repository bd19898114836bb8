# Tests that span processes: DDS layer tests (dds/), multi-process integration
# scenarios (integration/) and interop with independent readers and peers (interop/).
# Unit tests live next to the library they test.

# Child-process management shared by every multi-process test.
add_library(rover_test_support support/process.cpp)
add_library(rover::test_support ALIAS rover_test_support)
target_include_directories(rover_test_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/support")
rover_target_warnings(rover_test_support)

add_subdirectory(dds)
add_subdirectory(integration)
add_subdirectory(interop)
add_subdirectory(bridge)
add_subdirectory(operator)
add_subdirectory(security)
