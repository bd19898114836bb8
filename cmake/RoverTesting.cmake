# rover_cc_test(NAME <name> SOURCES <src...> LIBS <lib...> [LABELS <label...>] [TIMEOUT <s>]
#               [RESOURCE_LOCK <name>] [GTEST_FILTER <expr>])
# With ROVERLINK_BUILD_MEASUREMENT_TESTS=OFF a test labelled slow or interop is not
# made at all: callers that add to the target check if(TARGET <name>).
# One GoogleTest executable registered with CTest next to the library it tests
# (Abseil's absl_cc_test pattern). Test cases are discovered when ctest runs, not at
# build time, so a sanitizer build does not run tests while it compiles. GTEST_FILTER
# limits the discovered cases (e.g. "-Suite.Case" for a case that gets its own ctest
# entry with other properties).
function(rover_cc_test)
  if(NOT ROVERLINK_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(T "" "NAME;TIMEOUT;RESOURCE_LOCK;GTEST_FILTER" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT ROVERLINK_BUILD_MEASUREMENT_TESTS AND ("slow" IN_LIST T_LABELS OR "interop" IN_LIST T_LABELS))
    return()
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  # Instrumented builds run several times slower (cmake/RoverSanitizers.cmake).
  if(ROVERLINK_TEST_TIMEOUT_SCALE GREATER 1)
    math(EXPR T_TIMEOUT "${T_TIMEOUT} * ${ROVERLINK_TEST_TIMEOUT_SCALE}")
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main GTest::gmock)
  rover_target_warnings(${T_NAME})
  # Build the property list pairwise: an empty LABELS value would otherwise swallow
  # the next key (and a list value would split into several arguments).
  set(extra_properties TIMEOUT ${T_TIMEOUT})
  if(T_LABELS)
    string(REPLACE ";" "\\;" labels "${T_LABELS}")
    list(APPEND extra_properties LABELS "${labels}")
  endif()
  if(T_RESOURCE_LOCK)
    list(APPEND extra_properties RESOURCE_LOCK ${T_RESOURCE_LOCK})
  endif()
  set(filter)
  if(T_GTEST_FILTER)
    set(filter TEST_FILTER "${T_GTEST_FILTER}")
  endif()
  # Test names read "<executable>.<Suite>.<Test>", so `ctest -R model_` selects a component.
  gtest_discover_tests(${T_NAME}
    ${filter}
    DISCOVERY_MODE PRE_TEST
    DISCOVERY_TIMEOUT 30  # listing the cases of a sanitized binary on a loaded machine
    TEST_PREFIX "${T_NAME}."
    PROPERTIES ${extra_properties})
endfunction()

# rover_cc_benchmark(NAME <name> SOURCES <src...> LIBS <lib...>)
# A Google Benchmark executable; benchmarks are run by scripts/bench.sh, never by ctest.
function(rover_cc_benchmark)
  if(NOT ROVERLINK_BUILD_BENCHMARKS)
    return()
  endif()
  cmake_parse_arguments(B "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${B_NAME} ${B_SOURCES})
  target_link_libraries(${B_NAME} PRIVATE ${B_LIBS} benchmark::benchmark)
  rover_target_warnings(${B_NAME})
  set_target_properties(${B_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench")
endfunction()

# rover_stack_test(NAME <name> SOURCES <src...> LIBS <lib...> TIMEOUT <s> [USES <exe...>])
# A multi-process test: the real executables started as child processes on a private
# DDS domain. Label "integration"; RESOURCE_LOCK rover_stack keeps two of them from
# sharing the two cores (their real-time loops would measure the machine). rover_vehicle
# and every executable named in USES are built first and passed in as
# ROVER_<NAME>_BIN (rover_test_commander -> ROVER_TEST_COMMANDER_BIN), with
# ROVER_SOURCE_DIR for configs and courses. LABEL replaces the label "integration" (e.g.
# slow: a measurement the sanitizer stage leaves out). One label only: with PRE_TEST
# discovery a list of labels loses its escaping and swallows the RESOURCE_LOCK after it.
function(rover_stack_test)
  cmake_parse_arguments(S "" "NAME;TIMEOUT;LABEL" "SOURCES;LIBS;USES" ${ARGN})
  if(NOT S_LABEL)
    set(S_LABEL integration)
  endif()
  rover_cc_test(NAME ${S_NAME} SOURCES ${S_SOURCES} LIBS ${S_LIBS}
    LABELS ${S_LABEL} TIMEOUT ${S_TIMEOUT} RESOURCE_LOCK rover_stack)
  if(NOT TARGET ${S_NAME})
    return()
  endif()
  set(uses rover_vehicle ${S_USES})
  list(REMOVE_DUPLICATES uses)
  set(defs ROVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  foreach(exe IN LISTS uses)
    string(REGEX REPLACE "^rover_" "" short "${exe}")
    string(TOUPPER "${short}" short)
    list(APPEND defs ROVER_${short}_BIN="$<TARGET_FILE:${exe}>")
  endforeach()
  target_compile_definitions(${S_NAME} PRIVATE ${defs})
  add_dependencies(${S_NAME} ${uses})
endfunction()
