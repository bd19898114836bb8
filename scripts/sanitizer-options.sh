# Runtime options of the ASan + UBSan build (SANITIZE=address), sourced by
# scripts/test.sh; source it yourself before running a sanitized binary by hand:
#   . scripts/sanitizer-options.sh && build-asan/bin/rover-vehicle ...
#
# Everything stays on, with one exception: new_delete_type_mismatch. Debian's
# libfastrtps 2.9.1 deletes statistics readers/writers and RTPSReader objects through
# a base pointer of another size (its destructors, not this code); with that check on,
# every test that tears down a DDS participant fails inside the library. Nothing of
# ours is exempt otherwise: leaks, use-after-free, overflows and UBSan still fail the run.
#
# And one LeakSanitizer suppression for two tests: scripts/sanitizer-lsan.supp, a leak
# inside the same library's PKIDH when it rejects a peer certificate (expired, or from
# another CA). Only ctest's entries for those two secure_stack_test cases append it
# (with fast_unwind_on_malloc=0, which it needs) to the options below,
# tests/security/CMakeLists.txt; every other test runs without suppressions.
export ASAN_OPTIONS="new_delete_type_mismatch=0:detect_leaks=1:abort_on_error=0:halt_on_error=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
