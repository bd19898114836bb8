#!/usr/bin/env bash
# Builds roverlink and runs every test. This is the README's test command and what CI
# runs (.ci/run). Three stages, each failing the run (docs/BUILD.md):
#   1. static checks: every C++ file as .clang-format says (scripts/check-format.sh),
#      no function outside the tests over 100 lines (scripts/check-function-size.py);
#   2. the normal build (RelWithDebInfo, benchmarks built), then the whole suite (unit,
#      multi-process, interop) and, beside it, clang-tidy's committed checks
#      (.clang-tidy) on the C++ files changed in the last TIDY_COMMITS commits
#      (default 10; scripts/tidy.sh --all checks the whole tree);
#   3. the sanitizer stage (SANITIZER_PASS=1, which .ci/run sets): an ASan + UBSan build
#      in build-asan (build type Sanitize, no benchmarks; compiled at nice 19 beside
#      stage 2's suite, on the CPU time it leaves idle) and the unit and multi-process
#      tests under it (labels interop and slow excluded, the closed-loop estimator
#      measurements lightened, see SANITIZER_CTEST_EXCLUDE below). Any sanitizer
#      report, from a test or from a process a test started, fails the stage
#      (the two exceptions: scripts/sanitizer-options.sh).
# Cost on this 2-core machine: docs/BENCHMARKS.md "Build and test time".
# Environment: as scripts/build.sh; CTEST_ARGS adds ctest options to both test runs
# (e.g. -R model); SANITIZER_PASS=1 adds stage 3 (default 0 here, 1 in .ci/run).
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
bash scripts/setup.sh
bash scripts/setup-node.sh
export SKIP_SETUP=1  # once for every script below
stage_start=$(date +%s)
bash scripts/check-format.sh
python3 scripts/check-function-size.py
echo "test: format and function-size checks done in $(( $(date +%s) - stage_start )) s"

stage_start=$(date +%s)
bash scripts/build.sh
BUILD_DIR=${BUILD_DIR:-build}
ASAN_DIR=${ASAN_BUILD_DIR:-build-asan}
# The sanitizer build starts now, at the lowest priority, beside the suite and
# clang-tidy: the multi-process tests wait on their real-time loops most of the time
# (most of the two cores stay idle during the suite: docs/BENCHMARKS.md "Build and
# test time"), and a waking test process preempts a nice-19 compiler at once. Its output goes to a log shown in stage 3.
# Warnings as errors stay the normal build's job: -O1 (Sanitize) and -O2 warn about
# different things (-Wmaybe-uninitialized depends on inlining), and this stage checks
# run-time behaviour. The tests labelled slow and interop are not run there (below), so
# not built either.
asan_pid=""
asan_log="$ASAN_DIR.build.log"
if [[ "${SANITIZER_PASS:-0}" == 1 ]]; then
  # Its own process group, so that a failed stage 2 or an interrupt stops all of it. A
  # new session is also a new scheduler autogroup (Linux's autogroup: groups share
  # the CPU as equals whatever their processes' nice), so the group itself is set to
  # nice 19 as well where the kernel has autogroups.
  BUILD_DIR="$ASAN_DIR" SANITIZE=address BENCHMARKS=OFF MEASUREMENT_TESTS=OFF WERROR=OFF \
    setsid bash -c '{ echo 19 >/proc/self/autogroup; } 2>/dev/null; exec nice -n 19 bash scripts/build.sh' \
    >"$asan_log" 2>&1 &
  asan_pid=$!
  trap '[[ -z "$asan_pid" ]] || kill -- -"$asan_pid" 2>/dev/null || true' EXIT
  echo "test: sanitizer build started beside the suite at nice 19 ($asan_log)"
fi
# clang-tidy needs the build's compile database and nothing the tests use: it runs
# beside them, one job at the lowest priority, on the CPU time the multi-process
# tests leave idle (they wait on their real-time loops), and never ahead of a test.
tidy_log="$BUILD_DIR/tidy-stage.log"
(
  tidy_start=$(date +%s)
  BUILD_DIR="$BUILD_DIR" JOBS=1 nice -n 19 bash scripts/tidy.sh --commits "${TIDY_COMMITS:-10}"
  echo "test: clang-tidy done in $(( $(date +%s) - tidy_start )) s (beside the tests)"
) >"$tidy_log" 2>&1 &
tidy_pid=$!
echo "test: running ctest in $BUILD_DIR (clang-tidy beside it: $tidy_log)"
# Two jobs on two cores; multi-process tests take a RESOURCE_LOCK so they do not
# starve each other's real-time loops.
ctest_status=0
ctest --test-dir "$BUILD_DIR" --output-on-failure -j 2 --timeout 600 ${CTEST_ARGS:-} || ctest_status=$?
tidy_status=0
wait "$tidy_pid" || tidy_status=$?
cat "$tidy_log"
if [[ $ctest_status != 0 || $tidy_status != 0 ]]; then
  echo "test: stage 2 FAILED (ctest exit $ctest_status, clang-tidy exit $tidy_status)" >&2
  exit 1
fi
echo "test: build, clang-tidy and tests done in $(( $(date +%s) - stage_start )) s"

if [[ "${SANITIZER_PASS:-0}" == 1 ]]; then
  stage_start=$(date +%s)
  echo "test: sanitizer stage (ASan + UBSan) in $ASAN_DIR: waiting for its build"
  asan_status=0
  wait "$asan_pid" || asan_status=$?
  asan_pid=""
  cat "$asan_log"
  if [[ $asan_status != 0 ]]; then
    echo "test: sanitizer build FAILED (exit $asan_status)" >&2
    exit 1
  fi
  echo "test: sanitizer build done $(( $(date +%s) - stage_start )) s after the suite"
  # shellcheck source=scripts/sanitizer-options.sh
  . scripts/sanitizer-options.sh
  # Every instrumented process (tests and the executables they start, whose stderr a
  # test may not show) writes its ASan / LeakSanitizer report to a file here; any file
  # fails the stage. UBSan, linked with ASan, reports to stderr whatever log_path says
  # (GCC 12), and halt_on_error ends the process with an error; its report lines are
  # also looked for in ctest's output.
  reports="$(cd "$ASAN_DIR" && pwd)/sanitizer-reports"
  rm -rf "$reports" && mkdir -p "$reports"
  export ASAN_OPTIONS="$ASAN_OPTIONS:log_path=$reports/asan"
  # The closed-loop estimator measurements (20 seeds on each of three courses, and on
  # eight in ClosedLoopMeasure; 31 start phases of one step run; the turning, geometry
  # and start-up calibration sets, 10-30 runs each; the end pods' path sets on drop15
  # and stairs, the joints' zero, the vibration canceller and the calibration file
  # sets, 12-40 runs each) are left out: instrumented
  # they cost many times their stage-2 time (docs/BENCHMARKS.md "Estimator tests under
  # ASan + UBSan"). The same closed loop still runs under the sanitizer in the other
  # closed-loop tests (flat, ramp with 3 seeds, step and stairs with 3 seeds), and all
  # of them run in stage 2. Likewise the operator assistance's closed-loop sets but its
  # step40 one (10 seeds each). So are the discovery tests on namespace hosts (discovery
  # timing across hosts; the same participants with servers run here on loopback), the
  # memory bounds (the sanitizer's shadow memory is in every RSS), the recorded gamma
  # figure, and the secured peers' refusals, which are Fast DDS's access control (not
  # instrumented; the vehicle's own side of security, its credentials and their expiry,
  # still runs here).
  SANITIZER_CTEST_EXCLUDE=${SANITIZER_CTEST_EXCLUDE-'^discovery_server_test\.DiscoveryServerHosts\.|^bridge_snapshot_test\.BridgeSnapshot\.TheMemoryStaysWithinItsBoundUnderTwiceItsTraffic$|^live_test\.LiveTest\.StalledClientIsDroppedForAloneMemoryStaysBounded$|^sim_truth_test\.SimTruth\.RecordedGammaErrorMatchesTheVehiclesInProcessFigure$|^secure_stack_test\.SecureStack\.(CertificateThatExpiredWhileRunningIsRejectedByPeers|WithoutPublishPermissionOrFromAnotherCaNothingDrives|ARevokedEnclaveNeitherDrivesNorStarts|OperatorIdMarkerIsInNoSharedMemoryFileWhenSecured|OperatorIdMarkerIsOnTheWireOnlyWhenUnsecured)$|^estimator_closed_loop_test\.estimator_ClosedLoopMeasure\.|^assist_closed_loop_test\.AssistClosedLoop\.(OnStairsEveryRiserIsAnnouncedASecondAhead|OnTheSideSlopeTheStabilityWarningPrecedesTheWorstMarginByASecond|SpeedAssistanceStopsShortOfCriticalStabilityAndOffItChangesNothing)$|^estimator_closed_loop_test\.estimator_ClosedLoop\.(ClimbsRamp15StepAndStairsFromRest|EndPodsHoldWhenTheCentralPodMeetsTheRiserAtAnyStartPhase|TurningMissions|APlantTwoPercentOffItsConfig|TheStartUpCalibrationTakesOutTheGyroOffsets|AnEndPodsPathDoesNotTurnByAChangeItsAccelerometerDidNotFeel|APathDirectionIsHeldWhileItsAxleVelocityIsASmallDifferenceOfLargeOnes|TheJointsZeroAtStartTakesOutThePowerUpsOffsetChange|TheVibrationCancellerKeepsTheWheelsVibrationOutOfTheEstimate|TheCalibrationFileWithTheTurnTakesOutTheAccelerometerOffsets)$'}
  status=0
  ctest --test-dir "$ASAN_DIR" --output-on-failure -j 2 -LE 'interop|slow' \
    ${SANITIZER_CTEST_EXCLUDE:+-E "$SANITIZER_CTEST_EXCLUDE"} ${CTEST_ARGS:-} 2>&1 |
    tee "$ASAN_DIR/sanitizer-ctest.log" || status=$?
  if grep -qE '^[^ ]+:[0-9]+:[0-9]+: runtime error: ' "$ASAN_DIR/sanitizer-ctest.log"; then
    echo "test: UBSan reported in $ASAN_DIR/sanitizer-ctest.log" >&2
    status=1
  fi
  if compgen -G "$reports/*" >/dev/null; then
    echo "test: sanitizer reports (every instrumented process writes here: $reports):" >&2
    for f in "$reports"/*; do echo "== $f" >&2; cat "$f" >&2; done
    status=1
  fi
  if [[ $status != 0 ]]; then
    echo "test: sanitizer stage FAILED after $(( $(date +%s) - stage_start )) s" >&2
    exit "$status"
  fi
  echo "test: sanitizer stage done in $(( $(date +%s) - stage_start )) s"
fi
echo "test: all done in $(( $(date +%s) - start )) s"
