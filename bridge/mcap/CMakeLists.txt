# bridge/mcap: the pure MCAP writer / reader / info (text and JSON) / recover library
# (zstd + lz4, no DDS).
#   rover::mcap   used by bridge/record, bridge/play and bridge/app
add_library(rover_mcap
  src/compression.cpp
  src/crc32.cpp
  src/info.cpp
  src/info_json.cpp
  src/io.cpp
  src/reader.cpp
  src/reader_block.cpp
  src/reader_messages.cpp
  src/reader_scan.cpp
  src/reader_summary.cpp
  src/reader_verify.cpp
  src/recover.cpp
  src/rewrite.cpp
  src/wire.cpp
  src/writer.cpp)
add_library(rover::mcap ALIAS rover_mcap)
target_include_directories(rover_mcap PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>")
find_package(ZLIB REQUIRED)  # its crc32
target_link_libraries(rover_mcap PUBLIC rover::common nlohmann_json::nlohmann_json
  PRIVATE zstd::libzstd_shared PkgConfig::LZ4 ZLIB::ZLIB)
rover_target_warnings(rover_mcap)

rover_cc_test(NAME mcap_test
  TIMEOUT 300
  SOURCES test/test_files.cpp test/roundtrip_test.cpp test/malformed_test.cpp test/recover_test.cpp
    test/info_json_test.cpp test/rewrite_test.cpp
  LIBS rover::mcap)

# The fuzz entry point, also run by g++ builds as a bounded seeded-mutation pass.
# Instrumented, it keeps one core busy for minutes, at the lowest priority (the test
# lowers its own), so it runs beside the multi-process tests without taking their lock.
rover_cc_test(NAME mcap_fuzz_smoke
  TIMEOUT 300
  SOURCES test/test_files.cpp test/reader_fuzz.cpp test/fuzz_smoke_test.cpp
  LIBS rover::mcap)
if(TARGET mcap_fuzz_smoke)
  target_compile_definitions(mcap_fuzz_smoke PRIVATE
    ROVER_MCAP_FEATURES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../tests/interop/mcap_features")
endif()

# Independent reader: Node @mcap/core + @foxglove/omgidl-serialization decode what we wrote.
rover_cc_test(NAME mcap_node_reader
  TIMEOUT 300
  SOURCES test/node_reader_test.cpp
  LIBS rover::mcap rover::idl rover::schemas rover::test_support nlohmann_json::nlohmann_json)
if(TARGET mcap_node_reader)
  target_compile_definitions(mcap_node_reader PRIVATE
    ROVER_MCAP_NODE_READER_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../tests/interop/mcap_reader")
endif()

# Files from another writer (@mcap/core's record builders, tests/interop/mcap_features)
# covering every combination of the spec's optional features; recover checked by Node.
rover_cc_test(NAME mcap_feature_files
  TIMEOUT 300
  SOURCES test/test_files.cpp test/feature_files_test.cpp
  LIBS rover::mcap rover::test_support nlohmann_json::nlohmann_json)
if(TARGET mcap_feature_files)
  target_compile_definitions(mcap_feature_files PRIVATE
    ROVER_MCAP_FEATURES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../tests/interop/mcap_features")
endif()

rover_cc_benchmark(NAME mcap_bench SOURCES bench/mcap_bench.cpp LIBS rover::mcap)

# libFuzzer build of the reader (clang only): -DROVERLINK_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++
option(ROVERLINK_FUZZ "Build the libFuzzer target mcap_reader_fuzzer (needs clang)" OFF)
if(ROVERLINK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ROVERLINK_FUZZ needs clang++ (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  add_executable(mcap_reader_fuzzer test/reader_fuzz.cpp)
  target_link_libraries(mcap_reader_fuzzer PRIVATE rover::mcap)
  target_compile_options(mcap_reader_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(mcap_reader_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
  # The library is instrumented too, so coverage guides the fuzzer into the parser.
  target_compile_options(rover_mcap PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
  target_link_options(rover_mcap INTERFACE -fsanitize=address,undefined)
endif()
