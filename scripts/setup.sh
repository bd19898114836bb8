#!/usr/bin/env bash
# Installs every Debian package roverlink needs to build, test and run the demo.
# Idempotent and non-interactive: packages already present are left alone, the
# missing ones are named before they are installed.
#
#   scripts/setup.sh            build + test + demo dependencies
#   scripts/setup.sh --docker   also the container tooling (docker.io, debootstrap)
set -euo pipefail

want_docker=0
for arg in "$@"; do
  case "$arg" in
    --docker) want_docker=1 ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    *) echo "setup.sh: unknown option '$arg' (try --help)" >&2; exit 2 ;;
  esac
done

packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config git ca-certificates
  # a fast linker (cmake/RoverLinker.cmake; the build falls back to GNU ld without it)
  mold
  # DDS: Fast DDS 2.9 and its IDL code generator (needs a JRE); the discovery server
  # (`fastdds discovery`, docs/DEPLOYMENT.md)
  libfastrtps-dev libfastcdr-dev fastddsgen default-jre-headless fastdds-tools
  # math, logging, CLI, config, JSON
  libeigen3-dev libspdlog-dev libfmt-dev libcli11-dev libtomlplusplus-dev nlohmann-json3-dev
  # images (dashboard): only the OpenCV modules we link
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev libopencv-videoio-dev
  # MCAP compression
  libzstd-dev liblz4-dev
  zlib1g-dev
  # tests and benchmarks; the format and clang-tidy checks (scripts/check-format.sh,
  # scripts/tidy.sh)
  libgtest-dev libgmock-dev libbenchmark-dev clang-format clang-tidy
  # independent readers (npm) and multi-process tests
  nodejs npm procps iproute2 psmisc python3
  # the emulated radio link of the multi-host tests (tests/link, docs/LINKS.md): its
  # NFQUEUE rules and queue reader
  iptables libnetfilter-queue-dev
  # DDS interop peer
  cyclonedds-dev cyclonedds-tools
  # live Foxglove WebSocket server (rover-bridge live): websocketpp on standalone asio, TLS
  libwebsocketpp-dev libasio-dev openssl
  # URDF check of rt/robot_description (check_urdf)
  liburdfdom-tools
  # TLS (live server), DDS Security keystore (rover-keystore, the executables' enclave check)
  libssl-dev
)
if [[ $want_docker == 1 ]]; then
  packages+=(docker.io debootstrap)
fi

missing=()
for p in "${packages[@]}"; do
  # A package counts as present when dpkg says "install ok installed"; nodejs/npm may also
  # come from another source, so accept a working binary for those two.
  case "$p" in
    nodejs) command -v node >/dev/null 2>&1 && continue ;;
    npm) command -v npm >/dev/null 2>&1 && continue ;;
  esac
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

echo "setup: installing ${#missing[@]} missing packages: ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/tmp/roverlink-setup-apt.log 2>&1 || {
  echo "setup: apt-get install failed; last lines of /tmp/roverlink-setup-apt.log:" >&2
  tail -n 30 /tmp/roverlink-setup-apt.log >&2
  exit 1
}
echo "setup: done"
