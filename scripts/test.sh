#!/usr/bin/env bash
# Builds roverlink and runs every test. This is the README's test command and what CI
# runs (.ci/run). Three stages, each failing the run:
#   1. format: every C++ file as .clang-format says (scripts/check-format.sh);
#   2. the normal build (RelWithDebInfo, benchmarks built) and the whole suite
#      (unit, multi-process, interop);
#   3. the sanitizer pass: an ASan + UBSan build in build-asan (no benchmarks) and the
#      unit and multi-process tests under it (labels interop and slow excluded: the
#      Node readers and the 10 kHz load test measure nothing more under ASan).
# Environment: as scripts/build.sh; CTEST_ARGS adds ctest options to both test runs
# (e.g. -R model); SANITIZER_PASS=0 skips stage 3 (about half of the time).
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

if [[ "${SANITIZER_PASS:-1}" != 0 ]]; then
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
