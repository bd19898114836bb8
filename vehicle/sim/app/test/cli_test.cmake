# Runs rover-sim (path in TOOL) and checks its command line for MODE:
#   help            --help -> exit 0, documents the config file, the motors and the faults
#   unknown_option  unknown flag -> exit 2 and a message naming it
#   bad_flag        out-of-range fault value -> exit 2 and a message naming the flag
#   bad_course      a course that is neither built in nor a file -> exit 2 naming it
#   bad_config      out-of-range value in a config file -> exit 2 naming file and key
#   missing_config  config file that does not exist -> exit 2 naming the file
#   runs            the shipped config/sim.toml (SOURCE_DIR) for 0.5 s on DOMAIN,
#                   loopback only -> exit 0, its start line and the summary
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

function(expect_text needle)
  string(FIND "${text}" "${needle}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "expected '${needle}' in:\n${text}")
  endif()
endfunction()

set(dir "${CMAKE_CURRENT_BINARY_DIR}/sim_cli_${MODE}")
file(MAKE_DIRECTORY "${dir}")

if(MODE STREQUAL "help")
  run(--help)
  expect_rc(0)
  foreach(flag --config --vehicle-id --rate --setpoint-timeout --course --seed --start-x --no-sensor-noise
               --no-joint-encoders --duration --motor-time-constant --motor-accel-limit --fault-jitter-s
               --fault-drop --fault-duplicate --fault-reorder --fault-stall-at --fault-stall-for
               --fault-stuck-encoder --fault-stuck-at --fault-invalid-imu --fault-invalid-imu-at
               --fault-invalid-imu-for --fault-imu-nan --fault-clock-step-at --fault-clock-step-s --domain
               --log-level)
    expect_text("${flag}")
  endforeach()
elseif(MODE STREQUAL "unknown_option")
  run(--no-such-flag)
  expect_rc(2)
  expect_text("--no-such-flag")
elseif(MODE STREQUAL "bad_flag")
  run(--fault-drop 1.5)
  expect_rc(2)
  expect_text("--fault-drop")
elseif(MODE STREQUAL "bad_course")
  run(--course no_such_course --duration 0.1)
  expect_rc(2)
  expect_text("rover-sim: terrain: 'no_such_course' is neither a built-in course")
elseif(MODE STREQUAL "bad_config")
  file(WRITE "${dir}/bad.toml" "[faults]\ndrop_fraction = 2\n")
  run(--config "${dir}/bad.toml")
  expect_rc(2)
  expect_text("bad.toml: faults.drop_fraction: must be in [0, 1], got 2")
elseif(MODE STREQUAL "missing_config")
  run(--config "${dir}/missing.toml")
  expect_rc(2)
  expect_text("missing.toml")
elseif(MODE STREQUAL "runs")
  run(--config "${SOURCE_DIR}/config/sim.toml" --domain ${DOMAIN} --duration 0.5 --rate 100)
  expect_rc(0)
  expect_text("rover-sim 'rover1' up")
  expect_text("100 Hz")
  expect_text("frames published")
else()
  message(FATAL_ERROR "unknown MODE ${MODE}")
endif()
