# The DDS layer across real OS processes.
add_executable(dds_test_peer dds_test_peer.cpp)
target_link_libraries(dds_test_peer PRIVATE rover::dds CLI11::CLI11)
rover_target_warnings(dds_test_peer)

# Its two-process cases take the stack lock: a multi-process stack test beside them
# (four instrumented processes under ASan) can starve the reliable 500-sample run of its
# acknowledgments.
rover_cc_test(NAME dds_layer_test
  SOURCES dds_layer_test.cpp
  LIBS rover::dds rover::test_support
  LABELS dds
  TIMEOUT 120
  RESOURCE_LOCK rover_stack)
target_compile_definitions(dds_layer_test PRIVATE
  ROVER_DDS_TEST_PEER="$<TARGET_FILE:dds_test_peer>")
add_dependencies(dds_layer_test dds_test_peer)
