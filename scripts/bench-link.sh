#!/usr/bin/env bash
# Teleop over an emulated radio link (bench/link_bench.cpp says what is measured): the
# step mission with no dashboard frames, with frames under the operator's bulk cap, and
# with frames uncapped. Needs root and NFQUEUE (docs/LINKS.md). Not part of the test suite.
#
#   sudo bash scripts/bench-link.sh             # 3 runs per case
#   sudo RUNS=5 bash scripts/bench-link.sh
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
OUT=${BENCH_OUTPUT:-bench-results}
DOMAIN=${ROVER_BENCH_DOMAIN:-231}
cmake --build "$BUILD_DIR" --target link_bench >/dev/null
mkdir -p "$OUT"
{
  echo "machine: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores, $(uname -r)"
  echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg); date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
} | tee "$OUT/link_machine.txt"
"$BUILD_DIR/bench/link_bench" --bin-dir "$BUILD_DIR/bin" --mission missions/step_climb.mission \
  --runs "${RUNS:-3}" --domain "$DOMAIN" | tee "$OUT/link_radio.md"
echo "bench-link: results in $OUT/"
