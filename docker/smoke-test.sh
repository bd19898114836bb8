#!/usr/bin/env bash
# Container smoke test: builds the roverlink images and runs the compose stack
# (vehicle + recorder + operator on the step course), then checks the outputs.
#
#   docker/smoke-test.sh                 everything (install, daemon, base, images, run)
#   docker/smoke-test.sh --base-only     stop after the base image
#   docker/smoke-test.sh --build-only    stop after the images
#   docker/smoke-test.sh --vehicle-only  run only the vehicle service (~10 s) as the check
#   docker/smoke-test.sh --no-build      reuse the images as they are
#   docker/smoke-test.sh --secure        the stack secured (compose.secure.yaml): a
#                                        keystore made with the image's rover-keystore,
#                                        every service on its enclave, and the live
#                                        server checked to refuse a client without its
#                                        token (HTTP 401) and let one with it in (101)
#
# Steps, each skipped when already done (so re-runs are cheap and it is idempotent):
#   1. apt-get installs docker.io and docker-compose (and debootstrap when the base
#      image must be made) if they are missing;
#   2. starts dockerd in the background when none answers (log: $LOG_DIR/dockerd.log;
#      storage driver overlay2, else vfs; no bridge network, no iptables: this
#      machine allows loopback traffic only, so everything runs with host networking);
#   3. builds $BASE_IMAGE (Debian bookworm, debootstrap --variant=minbase from the
#      mirror apt uses here, then `docker import`) when the tag is missing -- no
#      registry is ever contacted;
#   4. builds the runtime image (docker/Dockerfile, context = repo root) and tags the
#      build stage as $BUILD_IMAGE (for its size and for debugging);
#   5. runs docker/compose.yaml: vehicle + recorder, then the operator's mission;
#      waits for the operator to exit, stops the others (SIGTERM);
#   6. checks: operator exit 0, >= 1 non-empty PNG (signature), one non-empty MCAP
#      with the magic at both ends; prints `rover-bridge info` of the recording.
# Exit 0 = pass. On failure: non-zero, with the compose logs. Containers it started
# are removed on exit (trap); the outputs stay in $ROVER_OUTPUT_DIR, the images and
# a dockerd it started stay up for the next run.
#
# Environment: BASE_IMAGE, ROVER_IMAGE, BUILD_IMAGE, ROVER_DOMAIN_ID (77),
#   ROVER_OUTPUT_DIR (docker/docker-output), JOBS (2), ROVER_TARGETS (all three),
#   OPERATOR_TIMEOUT_S (180), DEBIAN_MIRROR (from /etc/apt/sources.list.d/debian.sources).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(dirname "$here")

BASE_IMAGE=${BASE_IMAGE:-roverlink/bookworm-base:local}
ROVER_IMAGE=${ROVER_IMAGE:-roverlink/roverlink:local}
BUILD_IMAGE=${BUILD_IMAGE:-roverlink/roverlink-build:local}
ROVER_DOMAIN_ID=${ROVER_DOMAIN_ID:-77}
ROVER_OUTPUT_DIR=${ROVER_OUTPUT_DIR:-$here/docker-output}
JOBS=${JOBS:-2}
ROVER_TARGETS=${ROVER_TARGETS:-rover_vehicle rover_sim_app rover_operator rover_bridge rover_keystore}
OPERATOR_TIMEOUT_S=${OPERATOR_TIMEOUT_S:-180}
PROJECT=${COMPOSE_PROJECT_NAME:-roverlink-smoke}
ROVER_UID=10001
LOG_DIR=$ROVER_OUTPUT_DIR/logs
export ROVER_IMAGE ROVER_DOMAIN_ID ROVER_OUTPUT_DIR

mode=all
build=1
secure=0
for arg in "$@"; do
  case "$arg" in
    --base-only) mode=base ;;
    --build-only) mode=build ;;
    --vehicle-only) mode=vehicle ;;
    --no-build) build=0 ;;
    --secure) secure=1 ;;
    -h|--help) sed -n '2,38p' "$0"; exit 0 ;;
    *) echo "smoke-test: unknown option '$arg' (try --help)" >&2; exit 2 ;;
  esac
done

T0=$(date +%s)
declare -A timing=()
step() { printf '[smoke %4ds] %s\n' "$(( $(date +%s) - T0 ))" "$*"; }
fail() { printf '[smoke %4ds] FAIL: %s\n' "$(( $(date +%s) - T0 ))" "$*" >&2; exit 1; }
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
mkdir -p "$LOG_DIR"

# --- 1. tools ------------------------------------------------------------------
apt_install() {
  step "installing with apt-get: $* (log: $LOG_DIR/apt.log)"
  export DEBIAN_FRONTEND=noninteractive
  { $SUDO apt-get update -qq && $SUDO apt-get install -y -qq --no-install-recommends "$@"; } \
      >>"$LOG_DIR/apt.log" 2>&1 || { tail -n 30 "$LOG_DIR/apt.log" >&2; fail "apt-get install $*"; }
}
t=$(date +%s)
need=()
# docker.io brings dockerd + the CLI; a CLI alone is not enough when no daemon answers.
if ! command -v docker >/dev/null 2>&1 || { ! command -v dockerd >/dev/null 2>&1 && ! docker info >/dev/null 2>&1; }; then
  need+=(docker.io)
fi
if ! command -v docker-compose >/dev/null 2>&1 && ! docker compose version >/dev/null 2>&1; then
  need+=(docker-compose)
fi
if [[ ${#need[@]} -gt 0 ]]; then apt_install "${need[@]}"; else step "docker and compose present"; fi
if command -v docker-compose >/dev/null 2>&1; then
  compose_cmd=(docker-compose)
else
  compose_cmd=(docker compose)
fi
compose_files=(-f "$here/compose.yaml")
if [[ $secure == 1 ]]; then compose_files+=(-f "$here/compose.secure.yaml"); fi
compose() { "${compose_cmd[@]}" -p "$PROJECT" "${compose_files[@]}" "$@"; }
timing[tools]=$(( $(date +%s) - t ))

# --- 2. daemon -----------------------------------------------------------------
t=$(date +%s)
if docker info >/dev/null 2>&1; then
  step "dockerd already running ($(docker info -f '{{.Driver}}') storage)"
else
  started=0
  for driver in overlay2 vfs; do
    step "starting dockerd (storage driver $driver, log $LOG_DIR/dockerd.log)"
    # --bridge=none --iptables=false: no docker0 (172.17/16) and no NAT rules; every
    # container of this test uses the host network.
    $SUDO dockerd --storage-driver="$driver" --bridge=none --iptables=false --ip-masq=false \
        >>"$LOG_DIR/dockerd.log" 2>&1 &
    dockerd_pid=$!
    for _ in $(seq 1 60); do
      if docker info >/dev/null 2>&1; then started=1; break; fi
      kill -0 "$dockerd_pid" 2>/dev/null || break
      sleep 0.5
    done
    if [[ $started == 1 ]]; then break; fi
    step "dockerd with $driver did not come up; last log lines:"
    tail -n 5 "$LOG_DIR/dockerd.log" || true
    kill "$dockerd_pid" 2>/dev/null || true
    wait "$dockerd_pid" 2>/dev/null || true
  done
  [[ $started == 1 ]] || fail "could not start dockerd (see $LOG_DIR/dockerd.log)"
  step "dockerd up (pid $dockerd_pid, $(docker info -f '{{.Driver}}') storage; stays running for the next run)"
fi
timing[daemon]=$(( $(date +%s) - t ))

# --- 3. base image ---------------------------------------------------------------
t=$(date +%s)
if docker image inspect "$BASE_IMAGE" >/dev/null 2>&1; then
  step "base image $BASE_IMAGE present (cached)"
else
  command -v debootstrap >/dev/null 2>&1 || apt_install debootstrap
  mirror=${DEBIAN_MIRROR:-}
  if [[ -z $mirror && -f /etc/apt/sources.list.d/debian.sources ]]; then
    mirror=$(awk '/^URIs:/ {print $2; exit}' /etc/apt/sources.list.d/debian.sources)
  fi
  mirror=${mirror:-http://deb.debian.org/debian}
  rootfs=$(mktemp -d /var/tmp/roverlink-rootfs.XXXXXX)
  step "debootstrap bookworm (minbase) from $mirror into $rootfs (log $LOG_DIR/debootstrap.log)"
  $SUDO debootstrap --variant=minbase bookworm "$rootfs" "$mirror" >"$LOG_DIR/debootstrap.log" 2>&1 \
      || { tail -n 20 "$LOG_DIR/debootstrap.log" >&2; $SUDO rm -rf "$rootfs"; fail "debootstrap"; }
  # The same apt sources as this machine (bookworm, -updates, -security), so images
  # get the same package versions as the host build.
  if [[ -f /etc/apt/sources.list.d/debian.sources ]]; then
    $SUDO cp /etc/apt/sources.list.d/debian.sources "$rootfs/etc/apt/sources.list.d/debian.sources"
    $SUDO rm -f "$rootfs/etc/apt/sources.list"
  fi
  $SUDO rm -rf "$rootfs"/var/cache/apt/archives/*.deb "$rootfs"/var/lib/apt/lists/* "$rootfs"/var/log/*
  step "docker import -> $BASE_IMAGE"
  $SUDO tar -C "$rootfs" --numeric-owner -c . \
    | docker import --change 'ENV LANG=C.UTF-8' --change 'CMD ["/bin/bash"]' \
        --message "debootstrap --variant=minbase bookworm $mirror" - "$BASE_IMAGE" >/dev/null
  $SUDO rm -rf "$rootfs"
fi
timing[base]=$(( $(date +%s) - t ))
step "base image: $(docker image inspect -f '{{.Size}}' "$BASE_IMAGE" | awk '{printf "%.0f MB", $1/1e6}')"
if [[ $mode == base ]]; then step "done (--base-only)"; exit 0; fi

# --- 4. images -----------------------------------------------------------------
# docker build with a progress line every 60 s (the C++ build takes a while on 2 cores).
build_image() {
  local tag=$1 log=$2; shift 2
  DOCKER_BUILDKIT=0 docker build --force-rm --network host -f "$here/Dockerfile" \
      --build-arg BASE_IMAGE="$BASE_IMAGE" --build-arg JOBS="$JOBS" \
      --build-arg ROVER_TARGETS="$ROVER_TARGETS" -t "$tag" "$@" "$repo" >"$log" 2>&1 &
  local pid=$! last="" next=$(( $(date +%s) + 60 ))
  while kill -0 "$pid" 2>/dev/null; do
    sleep 5
    if (( $(date +%s) >= next )); then
      next=$(( next + 60 ))
      last=$(grep -aE '^Step [0-9]+/[0-9]+|^\[[0-9]+/[0-9]+\]' "$log" | tail -n 1 | cut -c1-100)
      [[ -n $last ]] && step "  building $tag: $last"
    fi
  done
  wait "$pid" || { tail -n 40 "$log" >&2; fail "docker build $tag (full log: $log)"; }
}
t=$(date +%s)
if [[ $build == 1 ]]; then
  # One build for both stages (two builds would compile twice whenever a file of the
  # context changes in between); the build stage's last layer is then tagged.
  step "building $ROVER_IMAGE (both stages; targets: $ROVER_TARGETS; log $LOG_DIR/image-build.log)"
  build_image "$ROVER_IMAGE" "$LOG_DIR/image-build.log"
  build_id=$(awk '/^Step [0-9]+\/[0-9]+ : FROM .* AS runtime/ {print last; exit} /^ ---> [0-9a-f]+$/ {last=$2}' \
      "$LOG_DIR/image-build.log")
  if [[ -n $build_id ]]; then docker tag "$build_id" "$BUILD_IMAGE"; else step "could not find the build stage's image id"; fi
else
  step "--no-build: using the existing images"
fi
timing[images]=$(( $(date +%s) - t ))
size_mb() { docker image inspect -f '{{.Size}}' "$1" 2>/dev/null | awk '{printf "%.0f MB", $1/1e6}'; }
step "image sizes: build $(size_mb "$BUILD_IMAGE"), runtime $(size_mb "$ROVER_IMAGE"), base $(size_mb "$BASE_IMAGE")"
step "executables in $ROVER_IMAGE: $(docker run --rm --network none "$ROVER_IMAGE" sh -c 'cd /usr/local/bin && ls rover-*' | tr '\n' ' ')"
if [[ $mode == build ]]; then step "done (--build-only)"; exit 0; fi

# --- 5. compose run ----------------------------------------------------------------
started_stack=0
on_exit() {
  local rc=$?
  if [[ $started_stack == 1 ]]; then
    if [[ $rc -ne 0 ]]; then
      echo "----- docker compose logs (also in $LOG_DIR/compose.log) -----" >&2
      compose logs --no-color >"$LOG_DIR/compose.log" 2>&1 || true
      tail -n 150 "$LOG_DIR/compose.log" >&2 || true
    fi
    compose down --remove-orphans -t 5 >/dev/null 2>&1 || true
  fi
  exit "$rc"
}
trap on_exit EXIT
trap 'exit 130' INT TERM

t=$(date +%s)
compose down --remove-orphans -t 5 >/dev/null 2>&1 || true  # a previous run's leftovers
rm -rf "$ROVER_OUTPUT_DIR/snapshots" "$ROVER_OUTPUT_DIR/recordings"
mkdir -p "$ROVER_OUTPUT_DIR/snapshots" "$ROVER_OUTPUT_DIR/recordings"
# The containers run as uid 10001 (non-root).
$SUDO chown "$ROVER_UID:$ROVER_UID" "$ROVER_OUTPUT_DIR/snapshots" "$ROVER_OUTPUT_DIR/recordings"
state_of() { docker inspect -f '{{.State.Status}} {{.State.ExitCode}}' "$1" 2>/dev/null || echo "missing -"; }

if [[ $mode == vehicle ]]; then
  step "compose: vehicle only (domain $ROVER_DOMAIN_ID), 10 s"
  started_stack=1
  compose up -d --no-build vehicle >>"$LOG_DIR/compose-up.log" 2>&1 || fail "compose up vehicle"
  sleep 10
  vid=$(compose ps -q vehicle)
  read -r status code < <(state_of "$vid")
  [[ $status == running ]] || fail "vehicle is '$status' (exit $code) after 10 s"
  compose stop -t 15 vehicle >/dev/null 2>&1
  read -r status code < <(state_of "$vid")
  compose logs --no-color >"$LOG_DIR/compose.log" 2>&1 || true
  [[ $code == 0 ]] || fail "vehicle exit code $code after SIGTERM (expected 0)"
  timing[run]=$(( $(date +%s) - t ))
  step "vehicle ran 10 s and stopped cleanly on SIGTERM; last log lines:"
  tail -n 5 "$LOG_DIR/compose.log"
  step "PASS (vehicle only) in $(( $(date +%s) - T0 )) s: tools ${timing[tools]} s, daemon ${timing[daemon]} s, base ${timing[base]} s, images ${timing[images]} s, run ${timing[run]} s"
  exit 0
fi

services=(sim vehicle recorder)
if [[ $secure == 1 ]]; then
  # The keystore, made by the image's own tool as the containers' user; only its
  # enclaves are mounted into the services.
  export ROVER_KEYSTORE_DIR=$ROVER_OUTPUT_DIR/keystore ROVER_LIVE_PORT=${ROVER_LIVE_PORT:-18765}
  $SUDO rm -rf "$ROVER_KEYSTORE_DIR" "$ROVER_OUTPUT_DIR/live"
  mkdir -p "$ROVER_KEYSTORE_DIR" "$ROVER_OUTPUT_DIR/live"
  $SUDO chown "$ROVER_UID:$ROVER_UID" "$ROVER_KEYSTORE_DIR" "$ROVER_OUTPUT_DIR/live"
  keystore() {
    docker run --rm --network none --user "$ROVER_UID:$ROVER_UID" -v "$ROVER_KEYSTORE_DIR:/keystore" \
        "$ROVER_IMAGE" rover-keystore "$@" >>"$LOG_DIR/keystore.log" 2>&1 || fail "rover-keystore $*"
  }
  keystore init /keystore
  for e in sim vehicle operator recorder live; do keystore create-enclave /keystore "$e"; done
  keystore verify /keystore
  step "keystore: $ROVER_KEYSTORE_DIR (enclaves sim, vehicle, operator, recorder, live; log $LOG_DIR/keystore.log)"
  services+=(live)
fi
step "compose: ${services[*]} up (domain $ROVER_DOMAIN_ID, outputs in $ROVER_OUTPUT_DIR)"
started_stack=1
compose up -d --no-build "${services[@]}" >>"$LOG_DIR/compose-up.log" 2>&1 \
    || { cat "$LOG_DIR/compose-up.log" >&2; fail "compose up ${services[*]}"; }
sleep 2  # let the recorder discover the vehicle before the mission starts
if [[ $secure == 1 ]]; then
  for _ in $(seq 60); do [[ -s $ROVER_OUTPUT_DIR/live/token ]] && break; sleep 0.5; done
  [[ -s $ROVER_OUTPUT_DIR/live/token ]] || fail "the live server wrote no token"
  without=$(bash "$repo/scripts/live-handshake.sh" "$ROVER_LIVE_PORT")
  with=$(bash "$repo/scripts/live-handshake.sh" "$ROVER_LIVE_PORT" "$($SUDO cat "$ROVER_OUTPUT_DIR/live/token")")
  step "live server on 127.0.0.1:$ROVER_LIVE_PORT: HTTP $without without the token, $with with it"
  [[ $without == 401 && $with == 101 ]] || fail "live server authentication: $without without the token, $with with it"
fi
step "compose: operator up (missions/step_climb.mission), waiting up to ${OPERATOR_TIMEOUT_S} s"
compose up -d --no-build --no-deps operator >>"$LOG_DIR/compose-up.log" 2>&1 \
    || { cat "$LOG_DIR/compose-up.log" >&2; fail "compose up operator"; }
oid=$(compose ps -q operator)
op_rc=$(timeout "$OPERATOR_TIMEOUT_S" docker wait "$oid") || fail "operator still running after ${OPERATOR_TIMEOUT_S} s"
step "operator exited with $op_rc; stopping recorder and vehicle (SIGTERM)"
rid=$(compose ps -q recorder)
vid=$(compose ps -q vehicle)
sid=$(compose ps -q sim)
if [[ $secure == 1 ]]; then
  lid=$(compose ps -q live)
  compose stop -t 15 live >/dev/null 2>&1 || true
  read -r _ live_rc < <(state_of "$lid")
  [[ $live_rc == 0 ]] || fail "live exit code $live_rc after SIGTERM"
fi
compose stop -t 15 recorder vehicle >/dev/null 2>&1 || true
compose stop -t 15 sim >/dev/null 2>&1 || true
compose logs --no-color >"$LOG_DIR/compose.log" 2>&1 || true
read -r _ rec_rc < <(state_of "$rid")
read -r _ veh_rc < <(state_of "$vid")
read -r _ sim_rc < <(state_of "$sid")
timing[run]=$(( $(date +%s) - t ))
step "exit codes: operator $op_rc, recorder $rec_rc, vehicle $veh_rc, sim $sim_rc"

# --- 6. checks -----------------------------------------------------------------
[[ $op_rc == 0 ]] || fail "operator exit code $op_rc"
[[ $rec_rc == 0 ]] || fail "recorder exit code $rec_rc after SIGTERM"
[[ $sim_rc == 0 ]] || fail "sim exit code $sim_rc after SIGTERM"
[[ $veh_rc == 0 ]] || fail "vehicle exit code $veh_rc after SIGTERM"

magic_png="89504e470d0a1a0a"
magic_mcap="894d434150300d0a"  # \x89 M C A P 0 \r \n, at the start and at the end
hex8() { od -An -tx1 -N8 "$@" | tr -d ' \n'; }
pngs=0
while IFS= read -r -d '' f; do
  [[ -s $f ]] || fail "empty snapshot $f"
  [[ $(hex8 "$f") == "$magic_png" ]] || fail "$f is not a PNG (signature $(hex8 "$f"))"
  pngs=$((pngs + 1))
done < <(find "$ROVER_OUTPUT_DIR/snapshots" -name '*.png' -print0)
[[ $pngs -ge 1 ]] || fail "no PNG snapshot in $ROVER_OUTPUT_DIR/snapshots"
step "snapshots: $pngs PNG files, signatures ok ($(du -sh "$ROVER_OUTPUT_DIR/snapshots" | cut -f1))"

mapfile -t mcaps < <(find "$ROVER_OUTPUT_DIR/recordings" -name '*.mcap')
[[ ${#mcaps[@]} -ge 1 ]] || fail "no MCAP recording in $ROVER_OUTPUT_DIR/recordings"
for f in "${mcaps[@]}"; do
  size=$(stat -c %s "$f")
  [[ $size -ge 16 ]] || fail "recording $f has $size bytes"
  [[ $(hex8 "$f") == "$magic_mcap" ]] || fail "$f: no MCAP magic at the start"
  [[ $(hex8 -j $((size - 8)) "$f") == "$magic_mcap" ]] || fail "$f: no MCAP magic at the end (unfinished file)"
  step "recording: ${f#"$ROVER_OUTPUT_DIR"/} ($size bytes), magic ok at both ends"
done
docker run --rm --network none -v "$ROVER_OUTPUT_DIR/recordings:/data/recordings:ro" "$ROVER_IMAGE" \
    bridge info "/data/recordings/$(basename "${mcaps[0]}")" >"$LOG_DIR/recording-info.txt" 2>&1 \
    || fail "rover-bridge info on the recording: $(cat "$LOG_DIR/recording-info.txt")"
sed 's/^/    /' "$LOG_DIR/recording-info.txt"

total=$(( $(date +%s) - T0 ))
summary="tools ${timing[tools]} s, daemon ${timing[daemon]} s, base image ${timing[base]} s, images ${timing[images]} s, compose run ${timing[run]} s, total $total s"
echo "$summary" >"$LOG_DIR/timings.txt"
step "PASS: $summary"
