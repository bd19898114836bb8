#!/usr/bin/env bash
# Builds roverlink and runs every test. This is the README's test command and what CI
# runs (.ci/run). Three stages, each failing the run:
#   1. format: every C++ file as .clang-format says (scripts/check-format.sh);
#   2. the normal build (RelWithDebInfo, benchmarks built) and the whole suite
#      (unit, multi-process, interop);
#   3. with SANITIZER_PASS=1 only (not yet in CI): an ASan + UBSan build in build-asan
#      (no benchmarks) and the unit and multi-process tests under it (labels interop
#      and slow excluded). Measured on a fresh clone of this 2-core machine
#      (2026-12-15): the build takes 965 s, and under ASan + UBSan at -O1 with asserts the
#      simulator and estimator tests run so slowly (one estimator test over its 120 s
#      timeout, 121 of 438 tests after 8 minutes) that the stage does not fit CI's
#      45-minute budget next to stages 1-2 (19 minutes); README "Build and test time".
# Environment: as scripts/build.sh; CTEST_ARGS adds ctest options to both test runs
# (e.g. -R model); SANITIZER_PASS=1 adds stage 3.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
bash scripts/setup.sh
stage_start=$(date +%s)
bash scripts/check-format.sh
bash scripts/build.sh
BUILD_DIR=${BUILD_DIR:-build}
echo "test: running ctest in $BUILD_DIR"
# Two jobs on two cores; multi-process tests take a RESOURCE_LOCK so they do not
# starve each other's real-time loops.
ctest --test-dir "$BUILD_DIR" --output-on-failure -j 2 --timeout 600 ${CTEST_ARGS:-}
echo "test: build and tests done in $(( $(date +%s) - stage_start )) s"

if [[ "${SANITIZER_PASS:-0}" == 1 ]]; then
  stage_start=$(date +%s)
  ASAN_DIR=${ASAN_BUILD_DIR:-build-asan}
  echo "test: sanitizer pass (ASan + UBSan) in $ASAN_DIR"
  # Warnings as errors stay the normal build's job: -O1 (Sanitize) and -O2 warn about
  # different things (-Wmaybe-uninitialized depends on inlining), and this stage checks
  # run-time behaviour.
  BUILD_DIR="$ASAN_DIR" SANITIZE=address BENCHMARKS=OFF WERROR=OFF bash scripts/build.sh
  # shellcheck source=scripts/sanitizer-options.sh
  . scripts/sanitizer-options.sh
  ctest --test-dir "$ASAN_DIR" --output-on-failure -j 2 --timeout 900 -LE 'interop|slow' ${CTEST_ARGS:-}
  echo "test: sanitizer pass done in $(( $(date +%s) - stage_start )) s"
fi
echo "test: all done in $(( $(date +%s) - start )) s"
