# Runs rover-vehicle (path in TOOL) and checks its command line for MODE:
#   help            --help -> exit 0, documents the config file and the real-time flags
#   unknown_option  unknown flag -> exit 2 and a message naming it
#   bad_flag        out-of-range flag value -> exit 2 and a message naming the flag
#   bad_config      out-of-range value in a config file -> exit 2 naming file and key
#   missing_config  config file that does not exist -> exit 2 naming the file
#   flag_overrides  a config file's loop.rate_hz, then --rate over it (runs 0.3 s on
#                   DOMAIN, loopback only) -> exit 0 and the rate it logs
#   unknown_plant   --plant that is neither built in nor a plant module -> exit 2
#                   naming the plant and where it looked
#   calibrate       --calibrate over the simulator's out-of-the-box IMUs (1 s, DOMAIN) ->
#                   exit 0, a calibration file with each IMU's offsets, which the vehicle
#                   then loads (--imu-calibration; without a file on these IMUs the
#                   vehicle warns, on the calibrated model it does not); with
#                   --calibrate-turn the rover turns half a revolution between two
#                   averages, with --calibrate-drive it then drives forward and back
#                   (exit 0, both logged and named in the file, each IMU's yaw
#                   alignment in it); --calibrate-turn or --calibrate-drive alone -> exit 2
#   bad_calibration --imu-calibration naming a missing or malformed file -> exit 2 naming
#                   the key and the file
cmake_minimum_required(VERSION 3.22)

function(run)
  execute_process(COMMAND "${TOOL}" ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err TIMEOUT 30)
  set(rc "${rc}" PARENT_SCOPE)
  set(text "${out}${err}" PARENT_SCOPE)
endfunction()

function(expect_rc want)
  if(NOT rc STREQUAL "${want}")
    message(FATAL_ERROR "expected exit ${want}, got ${rc}:\n${text}")
  endif()
endfunction()

function(expect_no_text needle)
  string(FIND "${text}" "${needle}" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "did not expect '${needle}' in:\n${text}")
  endif()
endfunction()

function(expect_text needle)
  string(FIND "${text}" "${needle}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "expected '${needle}' in:\n${text}")
  endif()
endfunction()

set(dir "${CMAKE_CURRENT_BINARY_DIR}/vehicle_cli_${MODE}")
file(MAKE_DIRECTORY "${dir}")

if(MODE STREQUAL "help")
  run(--help)
  expect_rc(0)
  foreach(flag --config --rt-priority --spin-us --cpu --cmd-timeout --plant --course)
    expect_text("${flag}")
  endforeach()
elseif(MODE STREQUAL "unknown_option")
  run(--no-such-flag)
  expect_rc(2)
  expect_text("--no-such-flag")
elseif(MODE STREQUAL "bad_flag")
  run(--rate 0)
  expect_rc(2)
  expect_text("--rate")
elseif(MODE STREQUAL "bad_config")
  file(WRITE "${dir}/bad.toml" "[loop]\nrate_hz = 0\n")
  run(--config "${dir}/bad.toml")
  expect_rc(2)
  expect_text("bad.toml: loop.rate_hz: must be in [1, 2000], got 0")
elseif(MODE STREQUAL "missing_config")
  run(--config "${dir}/missing.toml")
  expect_rc(2)
  expect_text("missing.toml")
elseif(MODE STREQUAL "flag_overrides")
  file(WRITE "${dir}/rate.toml" "[loop]\nrate_hz = 80\n")
  run(--config "${dir}/rate.toml" --domain ${DOMAIN} --duration 0.3)
  expect_rc(0)
  expect_text("loop 80 Hz")
  run(--config "${dir}/rate.toml" --rate 120 --domain ${DOMAIN} --duration 0.3)
  expect_rc(0)
  expect_text("loop 120 Hz")
elseif(MODE STREQUAL "unknown_plant")
  run(--plant nosuchplant --domain ${DOMAIN} --duration 0.3)
  expect_rc(2)
  expect_text("no plant named 'nosuchplant'")
  expect_text("rover_plant_nosuchplant.so")
elseif(MODE STREQUAL "calibrate")
  file(REMOVE "${dir}/imu.toml")
  run(--calibrate "${dir}/imu.toml" --calibrate-s 1 --sim-imu datasheet --domain ${DOMAIN})
  expect_rc(0)
  expect_text("calibrating the IMUs for 1 s")
  expect_text("imu.toml (set imu.calibration_file to it)")
  expect_text("front gyro offset")
  file(READ "${dir}/imu.toml" written)
  foreach(needle "[body]" "[front]" "[rear]" "gyro_bias_radps = [" "accel_bias_mps2 = [")
    string(FIND "${written}" "${needle}" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "expected '${needle}' in the calibration file:\n${written}")
    endif()
  endforeach()
  run(--imu-calibration "${dir}/imu.toml" --sim-imu datasheet --domain ${DOMAIN} --duration 0.3)
  expect_rc(0)
  expect_no_text("no IMU calibration file")
  # Out-of-the-box IMUs without a file drive, but the vehicle says what that costs; the
  # simulator's calibrated model needs none.
  run(--sim-imu datasheet --domain ${DOMAIN} --duration 0.3)
  expect_rc(0)
  expect_text("no IMU calibration file (imu.calibration_file, --imu-calibration)")
  run(--sim-imu calibrated --domain ${DOMAIN} --duration 0.3)
  expect_rc(0)
  expect_no_text("no IMU calibration file")
  file(REMOVE "${dir}/imu_turn.toml")
  run(--calibrate "${dir}/imu_turn.toml" --calibrate-s 1 --calibrate-turn --calibrate-drive --sim-imu datasheet
      --domain ${DOMAIN})
  expect_rc(0)
  expect_text("turns on the spot by half a revolution")
  expect_text("turned 18")
  expect_text("drives 0.36 m straight forward and back")
  expect_text("yaw alignment")
  file(READ "${dir}/imu_turn.toml" written)
  foreach(want "half a turn, at rest again" "straight forward and back" "yaw_alignment_rad = ")
    string(FIND "${written}" "${want}" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "expected '${want}' in the calibration file:\n${written}")
    endif()
  endforeach()
  run(--calibrate-turn)
  expect_rc(2)
  expect_text("--calibrate-turn requires --calibrate")
  run(--calibrate-drive)
  expect_rc(2)
  expect_text("--calibrate-drive requires --calibrate")
elseif(MODE STREQUAL "bad_calibration")
  run(--imu-calibration "${dir}/missing.toml" --domain ${DOMAIN} --duration 0.3)
  expect_rc(2)
  expect_text("imu.calibration_file")
  expect_text("missing.toml")
  file(WRITE "${dir}/bad.toml" "[body]\ngyro_bias_radps = [0, 0]\n")
  run(--imu-calibration "${dir}/bad.toml" --domain ${DOMAIN} --duration 0.3)
  expect_rc(2)
  expect_text("bad.toml: body.gyro_bias_radps")
else()
  message(FATAL_ERROR "unknown MODE ${MODE}")
endif()
