# The emulated radio link of the multi-host tests (docs/LINKS.md): rover-link-emulator
# (test tooling in build/bin, not installed), its pure part, a test helper that runs it
# in a NetnsHosts host, and the tests that measure it.
pkg_check_modules(NETFILTER_QUEUE REQUIRED IMPORTED_TARGET libnetfilter_queue)

# The pure part: profiles, their validation and the per-packet release decisions.
add_library(rover_link_model link_profile.cpp release_scheduler.cpp)
add_library(rover::link_model ALIAS rover_link_model)
target_include_directories(rover_link_model PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(rover_link_model PUBLIC rover::common fmt::fmt)
rover_target_warnings(rover_link_model)

rover_cc_test(NAME link_model_test
  SOURCES link_profile_test.cpp release_scheduler_test.cpp
  LIBS rover::link_model)

add_executable(rover_link_emulator emulator_main.cpp emulator.cpp egress_hooks.cpp nf_queue.cpp)
target_link_libraries(rover_link_emulator PRIVATE rover::link_model rover::cli_config PkgConfig::NETFILTER_QUEUE)
set_target_properties(rover_link_emulator PROPERTIES OUTPUT_NAME rover-link-emulator
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
rover_target_warnings(rover_link_emulator)

# UDP echo, ping, blast and sink run inside the test hosts.
add_executable(rover_link_probe link_probe.cpp)
target_link_libraries(rover_link_probe PRIVATE rover::cli_config nlohmann_json::nlohmann_json)
set_target_properties(rover_link_probe PROPERTIES OUTPUT_NAME link_probe
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
rover_target_warnings(rover_link_probe)

# rover::testing::EmulatedLink (emulated_link.hpp): the emulator in a host of a
# NetnsHosts. Linking it builds the emulator first and knows where it is.
add_library(rover_emulated_link emulated_link.cpp)
add_library(rover::emulated_link ALIAS rover_emulated_link)
target_include_directories(rover_emulated_link PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(rover_emulated_link PUBLIC rover_test_support)
target_compile_definitions(rover_emulated_link PRIVATE
  ROVER_LINK_EMULATOR_BIN="$<TARGET_FILE:rover_link_emulator>")
add_dependencies(rover_emulated_link rover_link_emulator)
rover_target_warnings(rover_emulated_link)

# One teleop run over an emulated link, scored from its recording (teleop_run.hpp), for
# tests/integration/teleop_link_test.cpp and bench/link_bench.cpp.
add_library(rover_teleop_run teleop_run.cpp)
add_library(rover::teleop_run ALIAS rover_teleop_run)
target_include_directories(rover_teleop_run PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(rover_teleop_run PUBLIC rover_emulated_link rover::mcap rover::dds rover::idl)
rover_target_warnings(rover_teleop_run)

# The emulated link measured between two hosts (root; skipped without): round trip,
# order, loss, rate, cuts; and the emulator's command line (no root needed). Locked
# like the other multi-host tests; label slow: a timing measurement, which the sanitizer
# stage leaves out.
rover_cc_test(NAME link_emulation_test
  SOURCES link_emulation_test.cpp
  LIBS rover::emulated_link nlohmann_json::nlohmann_json
  LABELS slow TIMEOUT 120 RESOURCE_LOCK rover_stack)
if(TARGET link_emulation_test)
  target_compile_definitions(link_emulation_test PRIVATE ROVER_LINK_PROBE_BIN="$<TARGET_FILE:rover_link_probe>")
  add_dependencies(link_emulation_test rover_link_probe)
endif()
