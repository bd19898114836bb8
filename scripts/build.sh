#!/usr/bin/env bash
# Configures and builds roverlink (after installing what it needs).
#   scripts/build.sh [--preset-like options via env]
# Environment: BUILD_DIR (default build), BUILD_TYPE (RelWithDebInfo),
#              SANITIZE ("" | address | thread), WERROR (ON in CI, else OFF), JOBS,
#              BENCHMARKS (ON | OFF: build the Google Benchmark targets, default ON),
#              DEBUG_INFO (full | lines: -g or -g1 in RelWithDebInfo; lines in CI, which
#              never opens a debugger and compiles a third faster with it, README
#              "Build and test time"; default full).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
if [[ -f tests/interop/mcap_reader/package-lock.json ]]; then
  bash scripts/setup-node.sh
fi

BUILD_DIR=${BUILD_DIR:-build}
SANITIZE=${SANITIZE:-}
# Sanitizer builds default to the Sanitize build type (-O1 -g1, cmake/RoverSanitizers.cmake).
if [[ -n "$SANITIZE" ]]; then BUILD_TYPE=${BUILD_TYPE:-Sanitize}; else BUILD_TYPE=${BUILD_TYPE:-RelWithDebInfo}; fi
if [[ -n "${CI:-}" ]]; then WERROR=${WERROR:-ON}; else WERROR=${WERROR:-OFF}; fi
JOBS=${JOBS:-$(nproc)}
BENCHMARKS=${BENCHMARKS:-ON}
if [[ -n "${CI:-}" ]]; then DEBUG_INFO=${DEBUG_INFO:-lines}; else DEBUG_INFO=${DEBUG_INFO:-full}; fi
debug_flags=()
case "$DEBUG_INFO" in
  full) debug_flags=(-DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -g -DNDEBUG") ;;
  lines) debug_flags=(-DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG") ;;
  *) echo "build: DEBUG_INFO must be full or lines, got '$DEBUG_INFO'" >&2; exit 2 ;;
esac

start=$(date +%s)
echo "build: configuring ${BUILD_DIR} (${BUILD_TYPE}${SANITIZE:+, sanitize=$SANITIZE}, werror=${WERROR}$([[ $BUILD_TYPE == RelWithDebInfo ]] && echo ", debug info $DEBUG_INFO"))"
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE="$BUILD_TYPE" \
  -DROVERLINK_SANITIZE="$SANITIZE" -DROVERLINK_WERROR="$WERROR" \
  -DROVERLINK_BUILD_BENCHMARKS="$BENCHMARKS" "${debug_flags[@]}" >"$BUILD_DIR.configure.log" 2>&1 || {
  cat "$BUILD_DIR.configure.log" >&2
  exit 1
}
echo "build: compiling with ${JOBS} jobs"
cmake --build "$BUILD_DIR" -j "$JOBS"
echo "build: done in $(( $(date +%s) - start )) s"
