#!/usr/bin/env bash
# The main job: builds roverlink, then runs the stack on the simulator.
#   rover-vehicle  (built-in simulator, step course: a 0.40 m step)
#   rover-operator (drives missions/step_climb.mission, writes dashboard snapshots)
#   rover-bridge   (records every DDS topic to MCAP)
# Output: demo-output/ with PNG snapshots, a video, recording.mcap and logs.
# Everything stays on this machine (localhost-only DDS profile).
# DEMO_SECURE=1: the same, secured with DDS Security (docs/SECURITY.md): a throw-away
# keystore in demo-output/keystore, one enclave per process, and the Foxglove live
# server (rover-bridge live) on the `live` enclave asking every client for its token
# (demo-output/live.token; the URL to open is printed).
# DEMO_PLANT=dds: the simulator as its own process behind the driver contract, as a
# robot's drivers are: rover-sim on the course, rover-vehicle --plant dds (docs/SIM.md).
# DEMO_BUILD=0: skip the build (scripts/demo-climbs.sh builds once for all its runs).
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ "${DEMO_BUILD:-1}" != 0 ]]; then bash scripts/build.sh; fi
BUILD_DIR=${BUILD_DIR:-build}
BIN="$BUILD_DIR/bin"
OUT=${DEMO_OUTPUT:-demo-output}
DOMAIN=${DEMO_DOMAIN:-$(( 10 + RANDOM % 90 ))}
COURSE=${DEMO_COURSE:-step40}
PLANT=${DEMO_PLANT:-sim}
case "$PLANT" in
  sim | dds) ;;
  *) echo "demo: DEMO_PLANT must be sim or dds, got '$PLANT'" >&2; exit 2 ;;
esac
MISSION=${DEMO_MISSION:-missions/step_climb.mission}
rm -rf "$OUT" && mkdir -p "$OUT/snapshots"

# Security: empty arrays = unsecured; with DEMO_SECURE=1 each process gets its enclave.
sec_vehicle=() sec_operator=() sec_recorder=() sec_sim=() sec_live=()
if [[ "${DEMO_SECURE:-0}" == 1 ]]; then
  KEYSTORE="$OUT/keystore"
  "$BIN/rover-keystore" init "$KEYSTORE" >"$OUT/keystore.log"
  for enclave in vehicle operator recorder sim live; do
    "$BIN/rover-keystore" create-enclave "$KEYSTORE" "$enclave" >>"$OUT/keystore.log"
  done
  "$BIN/rover-keystore" verify "$KEYSTORE" >>"$OUT/keystore.log"
  sec_vehicle=(--security-keystore "$KEYSTORE" --security-enclave vehicle)
  sec_operator=(--security-keystore "$KEYSTORE" --security-enclave operator)
  sec_recorder=(--security-keystore "$KEYSTORE" --security-enclave recorder)
  sec_sim=(--security-keystore "$KEYSTORE" --security-enclave sim)
  sec_live=(--security-keystore "$KEYSTORE" --security-enclave live)
  echo "demo: secured (DDS Security, keystore $KEYSTORE: enclaves vehicle, operator, recorder, sim, live)"
fi

pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
trap cleanup EXIT

echo "demo: DDS domain $DOMAIN, course $COURSE, plant $PLANT, mission $MISSION, output $OUT/"
"$BIN/rover-bridge" record --domain "$DOMAIN" ${sec_recorder[@]+"${sec_recorder[@]}"} -o "$OUT/recording.mcap" >"$OUT/bridge.log" 2>&1 &
pids+=($!)
# The vehicle drives the model on its own estimate (DEMO_ESTIMATOR=truth: on the
# simulator's configuration instead); scripts/demo-climbs.sh counts how many runs get
# the rover over the step (docs/BENCHMARKS.md).
plant_args=(--course "$COURSE")
if [[ "$PLANT" == dds ]]; then
  "$BIN/rover-sim" --domain "$DOMAIN" --course "$COURSE" --config config/sim.toml \
    ${sec_sim[@]+"${sec_sim[@]}"} >"$OUT/sim.log" 2>&1 &
  pids+=($!)
  plant_args=(--plant dds)
fi
"$BIN/rover-vehicle" --domain "$DOMAIN" "${plant_args[@]}" --config config/vehicle.toml \
  --estimator "${DEMO_ESTIMATOR:-estimator}" ${sec_vehicle[@]+"${sec_vehicle[@]}"} \
  >"$OUT/vehicle.log" 2>&1 &
pids+=($!)
if [[ "${DEMO_SECURE:-0}" == 1 ]]; then
  "$BIN/rover-bridge" live --domain "$DOMAIN" --port 0 --token-file "$OUT/live.token" \
    "${sec_live[@]}" >"$OUT/live.log" 2>&1 &
  pids+=($!)
  for _ in $(seq 50); do grep -q '?token=' "$OUT/live.log" 2>/dev/null && break; sleep 0.2; done
  live_url=$(grep -o 'ws://127\.0\.0\.1:[0-9]*/?token=[0-9a-f]*' "$OUT/live.log" | head -n 1 || true)
  [[ -n "$live_url" ]] || { echo "demo: the live server did not start:" >&2; tail -n 20 "$OUT/live.log" >&2; exit 1; }
  live_port=${live_url#ws://127.0.0.1:}
  live_port=${live_port%%/*}
  without=$(bash scripts/live-handshake.sh "$live_port")
  with=$(bash scripts/live-handshake.sh "$live_port" "$(cat "$OUT/live.token")")
  echo "demo: live server $live_url (Foxglove: Open connection); a client without the token gets HTTP $without, with it $with"
  [[ "$without" == 401 && "$with" == 101 ]] || { echo "demo: the live server's authentication misbehaves" >&2; exit 1; }
fi
sleep 1
echo "demo: operator driving (progress in $OUT/operator.log)"
if ! "$BIN/rover-operator" --domain "$DOMAIN" ${sec_operator[@]+"${sec_operator[@]}"} --mission "$MISSION" --output-dir "$OUT/snapshots" \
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
