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
