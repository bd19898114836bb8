# rover::units: kPi and the degree/radian conversions, header-only, no dependencies
# (the pure libraries use it too).
add_library(rover_units INTERFACE)
add_library(rover::units ALIAS rover_units)
target_include_directories(rover_units INTERFACE "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>")

# rover::common: the one logger, clocks (injectable), small shared helpers.
# No DDS, no OpenCV: every layer may depend on it.
add_library(rover_common
  src/file.cpp
  src/log.cpp
  src/clock.cpp
  src/stats.cpp
  src/status.cpp)
add_library(rover::common ALIAS rover_common)
target_include_directories(rover_common PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>")
target_link_libraries(rover_common PUBLIC spdlog::spdlog fmt::fmt Threads::Threads)
# Every log level compiled in, for every target that logs (they all link rover_common);
# the level is a runtime choice (rover/common/log.hpp).
target_compile_definitions(rover_common PUBLIC SPDLOG_ACTIVE_LEVEL=SPDLOG_LEVEL_TRACE)
rover_target_warnings(rover_common)

# TOML config helpers for the processes' config files.
add_library(rover_toml_config src/toml_config.cpp)
add_library(rover::toml_config ALIAS rover_toml_config)
target_include_directories(rover_toml_config PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>")
target_link_libraries(rover_toml_config PUBLIC rover::common tomlplusplus::tomlplusplus fmt::fmt)
rover_target_warnings(rover_toml_config)

# The config-then-flags command-line prologue of the executables (header-only).
add_library(rover_cli_config INTERFACE)
add_library(rover::cli_config ALIAS rover_cli_config)
target_link_libraries(rover_cli_config INTERFACE rover::common CLI11::CLI11)

# rover::status_testing: the GoogleTest assertion for a failed Status (tests only).
if(ROVERLINK_BUILD_TESTS)
  add_library(rover_status_testing INTERFACE)
  add_library(rover::status_testing ALIAS rover_status_testing)
  target_include_directories(rover_status_testing INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}/testing")
  target_link_libraries(rover_status_testing INTERFACE rover::common GTest::gtest)
endif()

# In roverlink's package (cmake/RoverInstall.cmake): what drivers link, with rover::dds.
rover_install_targets(rover_units rover_common rover_toml_config rover_cli_config)
rover_install_headers(include)

rover_cc_test(NAME common_test
  SOURCES test/file_test.cpp test/clock_test.cpp test/stats_test.cpp test/status_test.cpp
    test/toml_config_test.cpp
  LIBS rover::common rover::toml_config)
