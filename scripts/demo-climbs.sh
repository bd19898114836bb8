#!/usr/bin/env bash
# How often does the live demo climb the step? Runs the demo's stack (scripts/demo.sh:
# rover-vehicle on the step40 course driving on its own estimate, rover-operator with
# missions/step_climb.mission, rover-bridge recording) N times, each run with its own
# output directory and its own DDS domain, and decides per run from the recording
# whether the rover got over the 0.40 m step. Prints one line per run and k/N.
#   scripts/demo-climbs.sh [N]      (N defaults to 10)
# Environment: DEMO_CLIMBS_OUTPUT (default demo-climbs-output; run i writes to
# <it>/run-i), DEMO_BUILD=0 to skip the build, and what scripts/demo.sh reads
# (BUILD_DIR, DEMO_ESTIMATOR, DEMO_SECURE).
#
# Criterion (per run, from the simulator's truth rt/rover/sim/truth in the recording,
# not from the vehicle's estimate): the REAR pod's axle midpoint (the last axle to
# climb) stands at least 0.37 m higher at the end of the run than at its start. It is
# computed from the truth pose of B and the rear pod's joint angles with the geometry
# of config/vehicle.toml [geometry.rear] (pivot at O, p_JC_P = (-0.55, 0, 0.12)). The
# step is 0.40 m high: the rear axle is that much higher only with its wheels on the
# step's top; a rover stalled at the riser, or with the rear wheels still on or below
# it, fails. (The body's height alone would not do: with the front and central pods on
# top the body is already most of the way up.)
#
# Wheel commands, from the same recording: every recorded rt/rover/state is
# joined by its sensor_seq with its rt/rover/sim/truth; no commanded wheel rate may exceed twice the
# largest no-slip wheel rate of the motion that happened (with a 0.1 rad/s floor, as in
# the closed-loop harness), and while driving (both states DRIVING or DEGRADED) no wheel
# command may change between two successive states (consecutive seq) by more than
# [command] wheel_accel_limit_radps2 of config/vehicle.toml times the loop period times
# the cycles per state slot (rate_hz / state_rate_hz = 2): the shaper limits every cycle
# to the limit times the nominal period, and two successive states are at most one slot
# apart (a mode change posts an extra one in between). So the recording checks the limit
# over every 2 cycles, not every cycle. Stops are left out: a disable or a watchdog stop is its own fast ramp
# (stop_decel) and a fail-safe zero is immediate, by design (docs/CONTROL.md). A run
# that climbs but breaks either bound fails.
#
# Domains: each run reserves an id in 100-199 with the same machine-wide lock files as
# the tests' FreshDomainId() (/tmp/roverlink-test-domains/<id>.lock, flock), so runs
# never share a domain with a test or another run on this machine.
set -euo pipefail
cd "$(dirname "$0")/.."
N=${1:-10}
[[ "$N" =~ ^[1-9][0-9]*$ ]] || { echo "demo-climbs: N must be a positive integer (got '$N')" >&2; exit 2; }
OUT=${DEMO_CLIMBS_OUTPUT:-demo-climbs-output}
READER=tests/interop/mcap_reader
[[ -d "$READER/node_modules" ]] || bash scripts/setup-node.sh
if [[ "${DEMO_BUILD:-1}" != 0 ]]; then bash scripts/build.sh; fi
rm -rf "$OUT" && mkdir -p "$OUT"
LOCK_DIR=/tmp/roverlink-test-domains
mkdir -p "$LOCK_DIR" && chmod 1777 "$LOCK_DIR" 2>/dev/null || true

# Reserves a free domain id: opens its lock file on fd 9 and holds an exclusive flock
# until release_domain (or this script's exit).
reserve_domain() {
  local start=$(( RANDOM % 100 )) i id
  for (( i = 0; i < 100; ++i )); do
    id=$(( 100 + (start + i) % 100 ))
    exec 9>>"$LOCK_DIR/$id.lock"
    if flock -n 9; then DOMAIN=$id; return 0; fi
    exec 9>&-
  done
  echo "demo-climbs: all domain ids 100-199 are in use" >&2
  return 1
}
release_domain() { exec 9>&-; }

# Prints "<ok 0|1> <rear axle rise [m]> <final course x [m]> <truth samples> <max |cmd| /
# (2 max |no-slip|)> <max command step / limit>" for a recording (ok: climbed, both
# ratios <= 1).
judge() {
  # Run from the reader's directory so that its node_modules resolve.
  local file
  file=$(realpath "$1")
  local limit rate state_rate
  limit=$(sed -n 's/^wheel_accel_limit_radps2 *= *\([0-9.]*\).*/\1/p' config/vehicle.toml)
  rate=$(sed -n '0,/^rate_hz *= *\([0-9.]*\).*/s//\1/p' config/vehicle.toml | head -1)
  state_rate=$(sed -n 's/^state_rate_hz *= *\([0-9.]*\).*/\1/p' config/vehicle.toml)
  (cd "$READER" && node --input-type=module - "$limit" "$rate" "$state_rate" "$file") <<'JS'
import { decodeTopics, withMcap } from "./mcap_open.mjs";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
const path = process.argv[process.argv.length - 1];
const [accelLimit, loopRateHz, stateRateHz] = process.argv.slice(-4, -1).map(Number);  // [rad/s^2], [Hz]
// The largest command change two successive states may show (one state slot of cycles).
const maxStepRadps = accelLimit * Math.round(loopRateHz / stateRateHz) / loopRateHz;
const DRIVING = 1, DEGRADED = 5;  // rover::msg::VehicleMode
// Rear pod pivot and axle (config/vehicle.toml [geometry.rear]), R_BP = RotY(alpha) RotX(beta).
const pJC = [-0.55, 0.0, 0.12];
function rearAxleZ(t) {
  const q = t.orientation_wb;
  const [w, x, y, z] = [q.w, q.x, q.y, q.z];
  // Third row of R_WB.
  const r2 = [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)];
  const a = t.rear.alpha_rad, b = t.rear.beta_rad;
  const ca = Math.cos(a), sa = Math.sin(a), cb = Math.cos(b), sb = Math.sin(b);
  // RotX(b) p, then RotY(a): p_B = R_BP p_JC.
  const p1 = [pJC[0], cb * pJC[1] - sb * pJC[2], sb * pJC[1] + cb * pJC[2]];
  const pB = [ca * p1[0] + sa * p1[2], p1[1], -sa * p1[0] + ca * p1[2]];
  return t.position_w_m.z + r2[0] * pB[0] + r2[1] * pB[1] + r2[2] * pB[2];
}
await withMcap(path, async (reader) => {
  const decoders = new Map();
  for (const schema of reader.schemasById.values()) {
    if (schema.encoding !== "omgidl") continue;
    if (!schema.name.endsWith("SimTruth") && !schema.name.endsWith("VehicleState")) continue;
    decoders.set(schema.id, new MessageReader(schema.name, parseIDL(new TextDecoder().decode(schema.data))));
  }
  const errors = [];
  const topics = await decodeTopics(reader, decoders, 1e9, errors);
  const truth = topics["rt/rover/sim/truth"]?.lastMessages ?? [];
  if (truth.length === 0 || errors.length > 0) {
    process.stdout.write(`0 nan nan 0 ${errors.length ? errors[0] : "no rt/rover/sim/truth"}\n`);
    return;
  }
  const first = truth[0].message, last = truth[truth.length - 1].message;
  const rise = rearAxleZ(last) - rearAxleZ(first);
  // Wheel commands against the no-slip rates of the motion (joined by seq) and against
  // the acceleration limit between successive recorded states.
  const noSlipBySeq = new Map(truth.map((m) => [String(m.message.seq), m.message.no_slip_wheel_rate_radps]));
  const states = topics["rt/rover/state"]?.lastMessages ?? [];
  const maxAbs = (v) => Math.max(...Array.from(v, Math.abs));
  let ratio = 0, stepRatio = 0, joined = 0, prev = null;
  for (const { message: s } of states) {
    const cmd = s.wheel_rate_command_radps;
    const noSlip = noSlipBySeq.get(String(s.sensor_seq));
    if (noSlip !== undefined) {
      ++joined;
      ratio = Math.max(ratio, maxAbs(cmd) / Math.max(0.1, 2 * maxAbs(noSlip)));
    }
    const driving = (m) => m === DRIVING || m === DEGRADED;
    const successive = prev !== null && BigInt(s.seq) === BigInt(prev.seq) + 1n;
    if (successive && driving(prev.mode) && driving(s.mode)) {
      const step = Math.max(...Array.from(cmd, (c, i) => Math.abs(c - prev.wheel_rate_command_radps[i])));
      stepRatio = Math.max(stepRatio, step / maxStepRadps);
    }
    prev = s;
  }
  const ok = rise >= 0.37 && joined > 0 && ratio <= 1 && stepRatio <= 1 + 1e-9;  // at the limit: rounding
  process.stdout.write(
    `${ok ? 1 : 0} ${rise.toFixed(3)} ${last.course_x_m.toFixed(3)} ${truth.length} ${ratio.toFixed(2)} ${stepRatio.toFixed(2)}\n`);
});
JS
}

climbed=0
for (( run = 1; run <= N; ++run )); do
  reserve_domain
  dir="$OUT/run-$run"
  load_before=$(cut -d' ' -f1-3 /proc/loadavg)
  status=ok
  if ! DEMO_BUILD=0 DEMO_OUTPUT="$dir" DEMO_DOMAIN="$DOMAIN" bash scripts/demo.sh >"$OUT/run-$run.log" 2>&1; then
    status="demo.sh failed (see $OUT/run-$run.log)"
  fi
  release_domain
  load_after=$(cut -d' ' -f1-3 /proc/loadavg)
  verdict="0 nan nan 0 nan nan"
  [[ -f "$dir/recording.mcap" ]] && verdict=$(judge "$dir/recording.mcap" 2>>"$OUT/run-$run.log" || echo "0 nan nan 0 nan nan reader failed")
  read -r ok rise x n ratio step rest <<<"$verdict"
  [[ "$status" == ok ]] || ok=0
  climbed=$(( climbed + ok ))
  printf 'run %2d: domain %d, %s, rear axle rose %s m, O at course x %s m (%s truth samples), max |cmd| / 2 no-slip %s, max step / limit %s%s, load %s -> %s: %s\n' \
    "$run" "$DOMAIN" "$status" "$rise" "$x" "$n" "$ratio" "$step" "${rest:+ [$rest]}" "$load_before" "$load_after" \
    "$([[ $ok == 1 ]] && echo 'climbed, commands within bounds' || echo 'DID NOT CLIMB or a command out of bounds')"
done
echo "demo-climbs: climbed the step, every wheel command within its bounds, in $climbed/$N runs (outputs in $OUT/)"
[[ $climbed -eq $N ]]
