# DDS Security with the real executables and a keystore made by rover-keystore.
#
# In the ASan build the cases whose processes meet a peer certificate that the
# library rejects (one that expired while running, one from another CA, one revoked) are ctest
# entries of their own (and left out of the discovered cases): Debian's libfastrtps
# 2.9.1 leaks the X509 it rejects (scripts/sanitizer-lsan.supp says where and how to
# remove this). Suppressing that frame needs the slow unwinder (libcrypto, between
# malloc and the library frame, has no frame pointers), which is too slow for the
# other secured tests; so they go to these entries only. ctest's environment, not
# the test code, carries them: the test's own process runs a participant that can meet
# the rejected peer too, and its options are read before main(); every child (keystore
# tool, vehicle, commander) inherits them. The options are appended, so test.sh's
# log_path still sends every report to build-asan/sanitizer-reports, and any other leak
# still fails.
set(rejected_cert_cases
  SecureStack.CertificateThatExpiredWhileRunningIsRejectedByPeers
  SecureStack.ARevokedEnclaveNeitherDrivesNorStarts
  SecureStack.WithoutPublishPermissionOrFromAnotherCaNothingDrives)
set(rejected_cert_filter)
if(ROVERLINK_SANITIZE STREQUAL "address")
  list(JOIN rejected_cert_cases ":" rejected_cert_filter)
  set(rejected_cert_filter "-${rejected_cert_filter}")
endif()
rover_cc_test(NAME secure_stack_test
  SOURCES secure_stack_test.cpp
  LIBS rover::dds rover::mcap rover::test_support nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 300
  RESOURCE_LOCK rover_stack
  GTEST_FILTER "${rejected_cert_filter}")
target_compile_definitions(secure_stack_test PRIVATE
  ROVER_KEYSTORE_BIN="$<TARGET_FILE:rover_keystore>"
  ROVER_VEHICLE_BIN="$<TARGET_FILE:rover_vehicle>"
  ROVER_OPERATOR_BIN="$<TARGET_FILE:rover_operator>"
  ROVER_BRIDGE_BIN="$<TARGET_FILE:rover_bridge>"
  ROVER_TEST_COMMANDER_BIN="$<TARGET_FILE:rover_test_commander>"
  ROVER_STATE_PROBE_BIN="$<TARGET_FILE:rover_state_probe>"
  ROVER_WS_CLIENT_DIR="${PROJECT_SOURCE_DIR}/tests/interop/ws_client")
# nlohmann::json's accessors trip GCC 12's -Wnull-dereference after inlining (a false
# positive inside the header), as in live_test.
target_compile_options(secure_stack_test PRIVATE -Wno-null-dereference)
add_dependencies(secure_stack_test rover_keystore rover_vehicle rover_operator rover_bridge
  rover_test_commander rover_state_probe)
if(TARGET cyclone_peer)
  target_compile_definitions(secure_stack_test PRIVATE
    ROVER_CYCLONE_PEER_BIN="$<TARGET_FILE:cyclone_peer>"
    ROVER_CYCLONE_CONFIG="${PROJECT_SOURCE_DIR}/tests/interop/cyclone_peer/cyclone_loopback.xml")
  add_dependencies(secure_stack_test cyclone_peer)
endif()
if(ROVERLINK_SANITIZE STREQUAL "address")
  math(EXPR rejected_cert_timeout "300 * ${ROVERLINK_TEST_TIMEOUT_SCALE}")
  foreach(case IN LISTS rejected_cert_cases)
    add_test(NAME secure_stack_test.${case} COMMAND secure_stack_test --gtest_filter=${case})
    set_tests_properties(secure_stack_test.${case} PROPERTIES
      LABELS integration TIMEOUT ${rejected_cert_timeout} RESOURCE_LOCK rover_stack
      # A renamed case would otherwise run nothing and pass.
      FAIL_REGULAR_EXPRESSION "Running 0 tests"
      ENVIRONMENT_MODIFICATION
        "ASAN_OPTIONS=string_append::fast_unwind_on_malloc=0;LSAN_OPTIONS=string_append::suppressions=${PROJECT_SOURCE_DIR}/scripts/sanitizer-lsan.supp:print_suppressions=0")
  endforeach()
endif()
