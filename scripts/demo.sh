#!/usr/bin/env bash
# The main job: builds roverlink, then runs the stack on the simulator.
#   rover-vehicle  (built-in simulator, step course: a 0.40 m step)
#   rover-operator (drives missions/step_climb.mission, writes dashboard snapshots)
#   rover-bridge   (records every DDS topic to MCAP)
# Output: demo-output/ with PNG snapshots, a video, recording.mcap and logs.
# Everything stays on this machine (localhost-only DDS profile).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
BUILD_DIR=${BUILD_DIR:-build}
BIN="$BUILD_DIR/bin"
OUT=${DEMO_OUTPUT:-demo-output}
DOMAIN=${DEMO_DOMAIN:-$(( 10 + RANDOM % 90 ))}
COURSE=${DEMO_COURSE:-step40}
MISSION=${DEMO_MISSION:-missions/step_climb.mission}
rm -rf "$OUT" && mkdir -p "$OUT/snapshots"

pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
trap cleanup EXIT

echo "demo: DDS domain $DOMAIN, course $COURSE, mission $MISSION, output $OUT/"
"$BIN/rover-bridge" record --domain "$DOMAIN" -o "$OUT/recording.mcap" >"$OUT/bridge.log" 2>&1 &
pids+=($!)
# The vehicle drives the model on its own estimate (DEMO_ESTIMATOR=truth: on the
# simulator's configuration instead). It climbs the 0.40 m step with it (12 of 13 runs
# measured), but the contact angles it shows during and after the climb can be tens of
# degrees off: issue 4, docs/BENCHMARKS.md.
"$BIN/rover-vehicle" --domain "$DOMAIN" --course "$COURSE" --config config/vehicle.toml \
  --estimator "${DEMO_ESTIMATOR:-estimator}" \
  >"$OUT/vehicle.log" 2>&1 &
pids+=($!)
sleep 1
echo "demo: operator driving (progress in $OUT/operator.log)"
if ! "$BIN/rover-operator" --domain "$DOMAIN" --mission "$MISSION" --output-dir "$OUT/snapshots" \
  --wait-for-vehicle 20 --snapshot-period 1 --video "$OUT/dashboard.avi" --publish-frames 2 >"$OUT/operator.log" 2>&1; then
  echo "demo: operator failed; last lines:" >&2
  tail -n 20 "$OUT/operator.log" >&2
  exit 1
fi
sleep 0.5
cleanup
trap - EXIT
pids=()

echo "demo: recording summary"
"$BIN/rover-bridge" info "$OUT/recording.mcap" | tee "$OUT/recording-info.txt"
n_png=$(find "$OUT/snapshots" -name '*.png' | wc -l)
echo "demo: $n_png dashboard snapshots in $OUT/snapshots, recording $OUT/recording.mcap"
grep -E "stopped after|mode" "$OUT/vehicle.log" | tail -n 5 || true
[[ $n_png -gt 0 ]] || { echo "demo: no snapshots were written" >&2; exit 1; }
