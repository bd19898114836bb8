cmake_minimum_required(VERSION 3.22)
project(roverlink VERSION 0.1.0 LANGUAGES C CXX)

# roverlink: DDS teleoperation and monitoring for an articulated six-wheel rover.
# Layout: idl/ (wire contract + DDS layer), common/ (logging, clocks, CLI helpers),
# vehicle/, operator/, bridge/, tests/ (multi-process, interop), docker/.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# Position-independent static libraries: the simulator's plant module (a shared object that
# rover-vehicle loads, vehicle/sim_plant) links them too.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(ROVERLINK_WERROR "Treat warnings as errors (CI turns this on)" OFF)
set(ROVERLINK_SANITIZE "" CACHE STRING
    "Sanitizer build: empty, 'address' (ASan+UBSan) or 'thread' (TSan)")
option(ROVERLINK_BUILD_TESTS "Build unit, integration and interop tests" ON)
option(ROVERLINK_BUILD_BENCHMARKS "Build Google Benchmark targets" ON)
# OFF: the tests labelled slow or interop (measurements, other vendors) are not built;
# the sanitizer stage leaves them out (scripts/test.sh) and so need not compile them.
option(ROVERLINK_BUILD_MEASUREMENT_TESTS "Build the tests labelled slow and interop" ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(RoverWarnings)
include(RoverSanitizers)
include(RoverLinker)
include(RoverTesting)
include(RoverIdl)
include(RoverInstall)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
include(RoverOpenCV)
find_package(zstd REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
find_package(Threads REQUIRED)

if(ROVERLINK_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(ROVERLINK_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

add_subdirectory(common)
add_subdirectory(security)
add_subdirectory(idl)
add_subdirectory(vehicle)
rover_sanitize_optimize(vehicle/model vehicle/hw vehicle/sim vehicle/estimator vehicle/control)
add_subdirectory(operator)
add_subdirectory(bridge)
# The reference driver, built in tree from the same targets its own CMakeLists.txt
# finds out of tree with find_package(roverlink) (docs/DRIVERS.md).
add_subdirectory(drivers/reference)
# roverlink's package: every library installed above (rover_install_targets).
rover_install_package()
if(ROVERLINK_BUILD_TESTS)
  add_subdirectory(tests)
  if(ROVERLINK_BUILD_BENCHMARKS)
    add_subdirectory(bench)  # uses the test harness to start processes
  endif()
endif()
