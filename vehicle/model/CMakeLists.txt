# rover::model_geometry: mechanism geometry and configuration (data only).
add_library(rover_model_geometry INTERFACE)
add_library(rover::model_geometry ALIAS rover_model_geometry)
target_include_directories(rover_model_geometry INTERFACE
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>")
target_link_libraries(rover_model_geometry INTERFACE Eigen3::Eigen rover::units)

# rover::model: the kineto-static model (docs/MODEL.md). Eigen only, allocation-free
# per-cycle calls.
add_library(rover_model
  src/screws.cpp
  src/model.cpp)
add_library(rover::model ALIAS rover_model)
target_include_directories(rover_model PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>")
target_link_libraries(rover_model PUBLIC rover::model_geometry Eigen3::Eigen)
set_target_properties(rover_model PROPERTIES POSITION_INDEPENDENT_CODE ON)
rover_target_warnings(rover_model)
# The per-cycle path is small fixed-size Eigen code: -O3 (unrolling, vectorising the
# 6x6 products) is measurably faster than the default -O2 (docs/BENCHMARKS.md).
if(CMAKE_BUILD_TYPE MATCHES "Rel")
  target_compile_options(rover_model PRIVATE -O3)
endif()

# rover::model_config: Geometry from the vehicle's TOML config ([geometry] table).
add_library(rover_model_config
  src/config.cpp)
add_library(rover::model_config ALIAS rover_model_config)
target_link_libraries(rover_model_config PUBLIC rover::model_geometry rover::toml_config)
set_target_properties(rover_model_config PROPERTIES POSITION_INDEPENDENT_CODE ON)
rover_target_warnings(rover_model_config)

# In roverlink's package (cmake/RoverInstall.cmake): the geometry for rover::hw, and the
# model itself (pure Eigen) and its [geometry] config reader for drivers that want them.
# One include/ tree for all three.
rover_install_targets(rover_model_geometry rover_model rover_model_config)
rover_install_headers(include)

# rover-model: evaluates the model for one configuration and twist, prints JSON.
add_executable(rover_model_tool tool/rover_model_main.cpp)
target_link_libraries(rover_model_tool PRIVATE
  rover::model rover::model_config rover::cli_config CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(rover_model_tool PROPERTIES OUTPUT_NAME rover-model
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
rover_target_warnings(rover_model_tool)

rover_cc_test(NAME model_test
  SOURCES
    test/spatial_test.cpp
    test/screws_test.cpp
    test/inverse_test.cpp
    test/forward_test.cpp
    test/statics_test.cpp
  LIBS rover::model)

# Separate executable: it replaces the global operator new/delete to count allocations.
rover_cc_test(NAME model_alloc_test
  SOURCES test/alloc_test.cpp
  LIBS rover::model rover::alloc_counter)

rover_cc_test(NAME model_config_test
  SOURCES test/config_test.cpp
  LIBS rover::model_config)

if(ROVERLINK_BUILD_TESTS)
  add_test(NAME model_cli_json
    COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:rover_model_tool> -DMODE=json
            -P ${CMAKE_CURRENT_SOURCE_DIR}/test/cli_test.cmake)
  add_test(NAME model_cli_bad_value
    COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:rover_model_tool> -DMODE=bad_value
            -P ${CMAKE_CURRENT_SOURCE_DIR}/test/cli_test.cmake)
  add_test(NAME model_cli_unknown_option
    COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:rover_model_tool> -DMODE=unknown_option
            -P ${CMAKE_CURRENT_SOURCE_DIR}/test/cli_test.cmake)
  add_test(NAME model_cli_bad_config
    COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:rover_model_tool> -DMODE=bad_config
            -P ${CMAKE_CURRENT_SOURCE_DIR}/test/cli_test.cmake)
  add_test(NAME model_cli_help
    COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:rover_model_tool> -DMODE=help
            -P ${CMAKE_CURRENT_SOURCE_DIR}/test/cli_test.cmake)
endif()

rover_cc_benchmark(NAME model_bench
  SOURCES bench/model_bench.cpp
  LIBS rover::model)
