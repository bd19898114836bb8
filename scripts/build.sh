#!/usr/bin/env bash
# Configures and builds roverlink with a preset of CMakePresets.json (docs/BUILD.md).
# The preset: asan / tsan with SANITIZE=address / thread, ci when CI is set, else default.
# Environment, each overriding the preset: BUILD_DIR, BUILD_TYPE, WERROR (ON | OFF),
# BENCHMARKS (ON | OFF), MEASUREMENT_TESTS (ON | OFF: the tests labelled slow and interop),
# DEBUG_INFO (full | lines: -g or -g1 in RelWithDebInfo), JOBS.
# SKIP_SETUP=1: the caller ran scripts/setup.sh already (the README's two commands run
# it once for everything they call).
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ "${SKIP_SETUP:-0}" != 1 ]]; then
  bash scripts/setup.sh
  bash scripts/setup-node.sh
fi

SANITIZE=${SANITIZE:-}
case "$SANITIZE" in
  "") if [[ -n "${CI:-}" ]]; then preset=ci; else preset=default; fi ;;
  address) preset=asan ;;
  thread) preset=tsan ;;
  *) echo "build: SANITIZE must be empty, address or thread, got '$SANITIZE'" >&2; exit 2 ;;
esac
case "$preset" in
  asan) BUILD_DIR=${BUILD_DIR:-build-asan} ;;
  tsan) BUILD_DIR=${BUILD_DIR:-build-tsan} ;;
  *) BUILD_DIR=${BUILD_DIR:-build} ;;
esac
JOBS=${JOBS:-$(nproc)}
overrides=()
[[ -n "${BUILD_TYPE:-}" ]] && overrides+=(-DCMAKE_BUILD_TYPE="$BUILD_TYPE")
[[ -n "${WERROR:-}" ]] && overrides+=(-DROVERLINK_WERROR="$WERROR")
[[ -n "${BENCHMARKS:-}" ]] && overrides+=(-DROVERLINK_BUILD_BENCHMARKS="$BENCHMARKS")
[[ -n "${MEASUREMENT_TESTS:-}" ]] && overrides+=(-DROVERLINK_BUILD_MEASUREMENT_TESTS="$MEASUREMENT_TESTS")
case "${DEBUG_INFO:-}" in
  "") ;;
  full) overrides+=(-DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -g -DNDEBUG") ;;
  lines) overrides+=(-DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG") ;;
  *) echo "build: DEBUG_INFO must be full or lines, got '$DEBUG_INFO'" >&2; exit 2 ;;
esac

start=$(date +%s)
echo "build: configuring ${BUILD_DIR} (preset ${preset}${overrides[*]:+, ${overrides[*]}})"
cmake --preset "$preset" -B "$BUILD_DIR" "${overrides[@]}" >"$BUILD_DIR.configure.log" 2>&1 || {
  cat "$BUILD_DIR.configure.log" >&2
  exit 1
}
echo "build: compiling with ${JOBS} jobs"
cmake --build "$BUILD_DIR" -j "$JOBS"
echo "build: done in $(( $(date +%s) - start )) s"
