# Whole-stack benchmarks (run by hand or by scripts/bench.sh; never by ctest).
# Their shared harness: participants, percentiles, CPU time, the command -> wheel
# latency run with this process as the drivers, start -> first state.
add_library(rover_bench_harness STATIC harness.cpp)
target_include_directories(rover_bench_harness PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(rover_bench_harness PUBLIC rover::dds rover::test_support rover::common)
rover_target_warnings(rover_bench_harness)

add_executable(stack_bench stack_bench.cpp)
target_link_libraries(stack_bench PRIVATE rover_bench_harness CLI11::CLI11)
set_target_properties(stack_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench")
rover_target_warnings(stack_bench)

# The machine's interruption floor for a spinning real-time thread (docs/BENCHMARKS.md).
add_executable(interruptions interruptions.cpp)
target_link_libraries(interruptions PRIVATE CLI11::CLI11)
set_target_properties(interruptions PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench")
rover_target_warnings(interruptions)

# rover-bridge live: WebSocket vs raw DDS latency, CPU per client (docs/BENCHMARKS.md).
add_executable(live_bench live_bench.cpp)
target_link_libraries(live_bench PRIVATE rover_bench_harness CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(live_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench")
rover_target_warnings(live_bench)
# std::istreambuf_iterator and nlohmann::json trip GCC 12's -Wnull-dereference after
# inlining (false positives inside the system headers).
target_compile_options(live_bench PRIVATE -Wno-null-dereference)

# What DDS Security costs: latency, start-up and CPU, secured vs unsecured (docs/BENCHMARKS.md).
add_executable(secure_bench secure_bench.cpp)
target_link_libraries(secure_bench PRIVATE rover_bench_harness CLI11::CLI11)
set_target_properties(secure_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench")
rover_target_warnings(secure_bench)

# The vehicle over rover-sim against the in-process simulator, every course (docs/BENCHMARKS.md).
add_executable(closed_loop_dds closed_loop_dds.cpp)
target_link_libraries(closed_loop_dds PRIVATE rover::live_run CLI11::CLI11)
set_target_properties(closed_loop_dds PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench")
rover_target_warnings(closed_loop_dds)
add_dependencies(closed_loop_dds rover_vehicle rover_sim_app rover_bridge rover_test_commander)

# rover-bridge record: camera-sized throughput against the disk floor, and the snapshot
# memory's soak (docs/BENCHMARKS.md "Recording from DDS").
add_executable(record_bench record_bench.cpp)
target_link_libraries(record_bench PRIVATE rover_bench_harness rover::mcap rover::bridge_record CLI11::CLI11)
target_compile_definitions(record_bench PRIVATE
  ROVER_BRIDGE_BIN="$<TARGET_FILE:rover_bridge>"
  ROVER_BLOB_PUBLISHER="$<TARGET_FILE:blob_publisher>")
set_target_properties(record_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench")
rover_target_warnings(record_bench)
add_dependencies(record_bench rover_bridge blob_publisher)

# A Fast DDS Discovery Server against simple discovery on namespace hosts (root;
# scripts/bench-discovery.sh, docs/BENCHMARKS.md "Discovery server").
add_executable(discovery_bench discovery_bench.cpp)
target_link_libraries(discovery_bench PRIVATE rover_bench_harness rover::mcap CLI11::CLI11)
set_target_properties(discovery_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench")
rover_target_warnings(discovery_bench)
add_dependencies(discovery_bench rover_vehicle rover_bridge)

# Teleop over an emulated radio link, with and without dashboard frames (root;
# scripts/bench-link.sh, docs/BENCHMARKS.md "Teleop over a radio link").
add_executable(link_bench link_bench.cpp)
target_link_libraries(link_bench PRIVATE rover_bench_harness rover::teleop_run CLI11::CLI11)
set_target_properties(link_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench")
rover_target_warnings(link_bench)
add_dependencies(link_bench rover_vehicle rover_operator rover_bridge rover_link_emulator)
