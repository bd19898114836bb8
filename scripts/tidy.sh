#!/usr/bin/env bash
# clang-tidy with the committed check list (.clang-tidy) on roverlink's C++ sources
# outside the tests, from the compile database of a configured build (docs/BUILD.md).
#   scripts/tidy.sh --all            every source (about 10 minutes on 2 cores)
#   scripts/tidy.sh --commits N      the sources changed in the last N commits (CI: 10)
#   scripts/tidy.sh FILE...          these files
# A changed header is checked through the sources that include it. Any finding fails
# (WarningsAsErrors in .clang-tidy). Environment: BUILD_DIR (default build), JOBS.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
JOBS=${JOBS:-$(nproc)}
db="$BUILD_DIR/compile_commands.json"
[[ -f "$db" ]] || { echo "tidy: $db missing (configure a build first: scripts/build.sh)" >&2; exit 2; }
command -v run-clang-tidy >/dev/null || { echo "tidy: run-clang-tidy missing (run scripts/setup.sh)" >&2; exit 2; }

# The sources of the compile database outside tests and generated code.
mapfile -t all < <(python3 - "$db" <<'PY'
import json, os, re, sys
root = os.getcwd() + "/"
for entry in json.load(open(sys.argv[1])):
    path = os.path.relpath(os.path.join(entry["directory"], entry["file"]), root)
    if re.match(r"(bridge|common|drivers|idl|operator|security|vehicle|bench)/", path) and \
            not re.search(r"(^|/)tests?/", path):
        print(path)
PY
)

files=()
case "${1:-}" in
  --all) files=("${all[@]}") ;;
  --commits)
    [[ "${2:-}" =~ ^[0-9]+$ ]] || { echo "tidy: --commits needs a number of commits" >&2; exit 2; }
    count=$(git rev-list --count HEAD)
    base="HEAD~$(( $2 < count ? $2 : count - 1 ))"
    # A changed source is checked; a changed header through the sources of its
    # library (bridge/mcap/include/... or bridge/mcap/src/x.hpp: bridge/mcap/).
    prefixes=()
    while read -r c; do
      case "$c" in
        */include/*) prefixes+=("${c%%/include/*}/") ;;
        *.hpp) prefixes+=("$(dirname "$(dirname "$c")")/") ;;
        *) prefixes+=("$c") ;;
      esac
    done < <(git diff --name-only "$base" HEAD -- '*.cpp' '*.hpp')
    for source in "${all[@]}"; do
      for p in "${prefixes[@]}"; do
        if [[ "$source" == "$p" || ( "$p" == */ && "$source" == "$p"* ) ]]; then files+=("$source"); break; fi
      done
    done
    ;;
  --help | -h) sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
  "") echo "tidy: give --all, --commits N or files (--help)" >&2; exit 2 ;;
  -*) echo "tidy: unknown option '$1' (--help)" >&2; exit 2 ;;
  *) files=("$@") ;;
esac
if [[ ${#files[@]} == 0 ]]; then
  echo "tidy: no C++ source to check"
  exit 0
fi
echo "tidy: clang-tidy on ${#files[@]} source(s), ${JOBS} jobs"
log="$BUILD_DIR/tidy.log"
status=0
# -w: the compiler's own warnings are the build's job (GCC, -Werror in CI); clang
# warns on other things (Fast DDS's long double durations) and would fail here with
# the build's -Werror. Only the checks of .clang-tidy decide.
run-clang-tidy -p "$BUILD_DIR" -j "$JOBS" -quiet -extra-arg=-w "${files[@]/#/$PWD/}" >"$log" 2>&1 || status=$?
# Findings only (run-clang-tidy also prints each command and the count of warnings
# in system headers that clang-tidy suppressed).
sed 's/\x1b\[[0-9;]*m//g' "$log" | grep -E -A3 '(warning|error): ' || true
if [[ $status != 0 ]]; then
  echo "tidy: findings above (full log: $log)" >&2
  exit 1
fi
echo "tidy: clean"
