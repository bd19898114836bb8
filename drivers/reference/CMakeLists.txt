# rover-reference-driver: the reference driver of roverlink's plant contract
# (docs/DRIVERS.md), for a team to copy and fill in for its hardware.
#
# Out of tree, against an installed roverlink:
#   cmake --install <roverlink build> --prefix P
#   cmake -S drivers/reference -B b -DCMAKE_PREFIX_PATH=P && cmake --build b
# In roverlink's own tree (add_subdirectory) the same targets already exist.
cmake_minimum_required(VERSION 3.22)
project(rover_reference_driver VERSION 0.1.0 LANGUAGES CXX)

if(NOT TARGET rover::hw_wire)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
  endif()
  find_package(roverlink 0.1 REQUIRED)
endif()

add_executable(rover_reference_driver
  src/main.cpp
  src/driver.cpp
  src/stand_in_hardware.cpp)  # replace with your HardwareInterface
target_include_directories(rover_reference_driver PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(rover_reference_driver PRIVATE
  rover::hw_wire rover::dds rover::dds_cli rover::common)
set_target_properties(rover_reference_driver PROPERTIES OUTPUT_NAME rover-reference-driver
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
if(COMMAND rover_target_warnings)
  rover_target_warnings(rover_reference_driver)  # roverlink's own warning set in its tree
else()
  target_compile_options(rover_reference_driver PRIVATE -Wall -Wextra -Wpedantic -Wconversion)
endif()
