#!/usr/bin/env bash
# A Fast DDS Discovery Server against simple discovery, V vehicles on H hosts made of
# network namespaces (bench/discovery_bench.cpp says what is measured). Needs root and
# `fastdds` (scripts/setup.sh installs fastdds-tools). Not part of the test suite.
#
#   sudo bash scripts/bench-discovery.sh            # 8 vehicles on 4 hosts, then the restart case
#   sudo LARGE=1 bash scripts/bench-discovery.sh    # also 64 vehicles on 8 hosts (lower rates)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
OUT=${BENCH_OUTPUT:-bench-results}
DOMAIN=${ROVER_BENCH_DOMAIN:-230}
cmake --build "$BUILD_DIR" --target discovery_bench rover_vehicle rover_bridge >/dev/null
mkdir -p "$OUT"
bench="$BUILD_DIR/bench/discovery_bench"
{
  echo "machine: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores, $(uname -r)"
  echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg); date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
} | tee "$OUT/discovery_machine.txt"
"$bench" --bin-dir "$BUILD_DIR/bin" --domain "$DOMAIN" --vehicles 8 --hosts 4 --seconds 25 \
  | tee "$OUT/discovery_8x4.md"
"$bench" --bin-dir "$BUILD_DIR/bin" --domain "$DOMAIN" --vehicles 8 --hosts 4 --case server --restart \
  | tee "$OUT/discovery_8x4_restart.md"
if [[ ${LARGE:-0} == 1 ]]; then
  # 64 vehicles at the default 100 Hz loop leave two cores no room: a 20 Hz loop and a
  # 10 Hz state, started 100 ms apart.
  "$bench" --bin-dir "$BUILD_DIR/bin" --domain "$DOMAIN" --vehicles 64 --hosts 8 --seconds 45 --window 15 \
    --loop-rate 20 --state-rate 10 --stagger-ms 100 | tee "$OUT/discovery_64x8.md"
fi
echo "bench-discovery: results in $OUT/"
