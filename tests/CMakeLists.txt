# Tests that span processes: DDS layer tests (dds/), multi-process integration
# scenarios (integration/) and interop with independent readers and peers (interop/).
# Unit tests live next to the library they test.

# Child-process management shared by every multi-process test, and (header-only, for
# the tests that also link rover::dds) the stack tests' fixture and stop checks.
add_library(rover_test_support support/process.cpp support/command.cpp support/tls_certs.cpp
  support/netns.cpp)
add_library(rover::test_support ALIAS rover_test_support)
target_include_directories(rover_test_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/support")
target_link_libraries(rover_test_support PUBLIC nlohmann_json::nlohmann_json)

# A closed-loop run of the live stack scored from its recording (support/live_run.hpp,
# support/run_score.hpp), for the integration tests and the closed-loop benchmark.
add_library(rover_live_run support/run_score.cpp support/live_run.cpp)
add_library(rover::live_run ALIAS rover_live_run)
target_link_libraries(rover_live_run PUBLIC rover_test_support rover::sim rover::assist rover::mcap rover::idl rover::dds
  fmt::fmt)
target_compile_definitions(rover_live_run PRIVATE ROVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rover_target_warnings(rover_live_run)

# A recorded closed-loop run's sensor frames through the vehicle's frame gate and
# estimator, offline, scored like the run (support/estimator_replay.cpp).
add_executable(rover_estimator_replay support/estimator_replay.cpp)
target_link_libraries(rover_estimator_replay PRIVATE rover::live_run rover::vehicle_core rover::hw_wire
  rover::topics CLI11::CLI11)
set_target_properties(rover_estimator_replay PROPERTIES OUTPUT_NAME estimator_replay
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
rover_target_warnings(rover_estimator_replay)

# Gives a non-C++ test (a CMake script) its domain id from FreshDomainId().
add_executable(rover_with_fresh_domain support/with_fresh_domain.cpp)
target_link_libraries(rover_with_fresh_domain PRIVATE rover_test_support)
set_target_properties(rover_with_fresh_domain PROPERTIES OUTPUT_NAME with_fresh_domain
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
rover_target_warnings(rover_with_fresh_domain)
rover_target_warnings(rover_test_support)

# Counting global operator new/delete for "no allocation per cycle" tests (one
# executable each: it replaces the allocator of the whole program).
add_library(rover_alloc_counter support/alloc_counter.cpp)
add_library(rover::alloc_counter ALIAS rover_alloc_counter)
target_include_directories(rover_alloc_counter PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/support")
rover_target_warnings(rover_alloc_counter)

add_subdirectory(dds)
add_subdirectory(integration)
add_subdirectory(interop)
add_subdirectory(bridge)
add_subdirectory(operator)
add_subdirectory(security)
add_subdirectory(drivers)
add_subdirectory(link)
