#!/usr/bin/env bash
# Builds roverlink and runs every test (unit, multi-process, interop). This is the
# README's test command and what CI runs (.ci/run).
# Environment: as scripts/build.sh; CTEST_ARGS adds ctest options (e.g. -R model).
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
bash scripts/build.sh
BUILD_DIR=${BUILD_DIR:-build}
echo "test: running ctest"
# Two jobs on two cores; multi-process tests take a RESOURCE_LOCK so they do not
# starve each other's real-time loops.
ctest --test-dir "$BUILD_DIR" --output-on-failure -j 2 --timeout 600 ${CTEST_ARGS:-}
echo "test: all done in $(( $(date +%s) - start )) s"
