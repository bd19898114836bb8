#!/usr/bin/env bash
# Runs every benchmark in one go and writes the results to bench-results/:
# the per-library Google Benchmarks (model, sim, estimator, dashboard, MCAP) and the
# whole-stack benchmark (latency against raw Fast DDS, start-up, CPU, loop timing).
# Numbers belong in docs/BENCHMARKS.md with the machine they came from; nothing
# here passes or fails on speed.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
BUILD_DIR=${BUILD_DIR:-build}
OUT=${BENCH_OUTPUT:-bench-results}
mkdir -p "$OUT"
{
  echo "machine: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores, $(uname -r)"
  echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ), commit $(git rev-parse --short HEAD 2>/dev/null || echo '?')"
} | tee "$OUT/machine.txt"
for b in model_bench sim_bench estimator_bench dashboard_bench mcap_bench; do
  exe="$BUILD_DIR/bench/$b"
  [[ -x "$exe" ]] || { echo "bench: $b not built, skipped"; continue; }
  echo "bench: $b"
  "$exe" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
    --benchmark_out="$OUT/$b.json" --benchmark_out_format=json | tee "$OUT/$b.txt"
done
echo "bench: stack_bench (about 2 minutes)"
"$BUILD_DIR/bench/stack_bench" --bin-dir "$BUILD_DIR/bin" --seconds "${STACK_SECONDS:-20}" \
  | tee "$OUT/stack_bench.md"
echo "bench: stack_bench with the vehicle loop on SCHED_FIFO and a 2 ms spin (needs root)"
"$BUILD_DIR/bench/stack_bench" --bin-dir "$BUILD_DIR/bin" --seconds "${STACK_SECONDS:-20}" \
  --vehicle-arg=--rt-priority=40 --vehicle-arg=--spin-us=2000 | tee "$OUT/stack_bench_rt.md"
echo "bench: secure_bench (DDS Security vs unsecured, about 2 minutes)"
"$BUILD_DIR/bench/secure_bench" --bin-dir "$BUILD_DIR/bin" --seconds "${STACK_SECONDS:-20}" \
  | tee "$OUT/secure_bench.md"
echo "bench: interruptions (the machine's floor for a spinning SCHED_FIFO thread)"
"$BUILD_DIR/bench/interruptions" | tee "$OUT/interruptions.md"
echo "bench: results in $OUT/"
