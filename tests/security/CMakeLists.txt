# DDS Security with the real executables and a keystore made by rover-keystore.
#
# In the ASan build the expired-certificate case is its own ctest entry (and left out
# of the discovered cases): every process of it meets a peer whose certificate expired,
# and Debian's libfastrtps 2.9.1 leaks the X509 it rejects
# (scripts/sanitizer-lsan.supp says where and how to remove this). Suppressing that
# frame needs the slow unwinder (libcrypto, between malloc and the library frame, has
# no frame pointers), which is too slow for the other secured tests; so both go to
# this one entry only. ctest's environment, not the test code, carries them: the
# test's own process runs a participant that meets the expired peer too, and its
# options are read before main(); every child (keystore tool, vehicle, commander)
# inherits them. The options are appended, so test.sh's log_path still sends every
# report to build-asan/sanitizer-reports, and a leak anywhere else still fails.
set(expiry_case SecureStack.CertificateThatExpiredWhileRunningIsRejectedByPeers)
set(expiry_filter)
if(ROVERLINK_SANITIZE STREQUAL "address")
  set(expiry_filter "-${expiry_case}")
endif()
rover_cc_test(NAME secure_stack_test
  SOURCES secure_stack_test.cpp
  LIBS rover::dds rover::mcap rover::test_support
  LABELS integration
  TIMEOUT 300
  RESOURCE_LOCK rover_stack
  GTEST_FILTER "${expiry_filter}")
target_compile_definitions(secure_stack_test PRIVATE
  ROVER_KEYSTORE_BIN="$<TARGET_FILE:rover_keystore>"
  ROVER_VEHICLE_BIN="$<TARGET_FILE:rover_vehicle>"
  ROVER_OPERATOR_BIN="$<TARGET_FILE:rover_operator>"
  ROVER_BRIDGE_BIN="$<TARGET_FILE:rover_bridge>"
  ROVER_TEST_COMMANDER_BIN="$<TARGET_FILE:rover_test_commander>"
  ROVER_STATE_PROBE_BIN="$<TARGET_FILE:rover_state_probe>")
add_dependencies(secure_stack_test rover_keystore rover_vehicle rover_operator rover_bridge
  rover_test_commander rover_state_probe)
if(TARGET cyclone_peer)
  target_compile_definitions(secure_stack_test PRIVATE
    ROVER_CYCLONE_PEER_BIN="$<TARGET_FILE:cyclone_peer>"
    ROVER_CYCLONE_CONFIG="${PROJECT_SOURCE_DIR}/tests/interop/cyclone_peer/cyclone_loopback.xml")
  add_dependencies(secure_stack_test cyclone_peer)
endif()
if(ROVERLINK_SANITIZE STREQUAL "address")
  add_test(NAME secure_stack_test.${expiry_case} COMMAND secure_stack_test --gtest_filter=${expiry_case})
  math(EXPR expiry_timeout "300 * ${ROVERLINK_TEST_TIMEOUT_SCALE}")
  set_tests_properties(secure_stack_test.${expiry_case} PROPERTIES
    LABELS integration TIMEOUT ${expiry_timeout} RESOURCE_LOCK rover_stack
    # A renamed case would otherwise run nothing and pass.
    FAIL_REGULAR_EXPRESSION "Running 0 tests"
    ENVIRONMENT_MODIFICATION
      "ASAN_OPTIONS=string_append::fast_unwind_on_malloc=0;LSAN_OPTIONS=string_append::suppressions=${PROJECT_SOURCE_DIR}/scripts/sanitizer-lsan.supp:print_suppressions=0")
endif()
