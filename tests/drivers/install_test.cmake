# install_test: roverlink's package as a driver team uses it (docs/DRIVERS.md).
#   1. cmake --install BUILD_DIR into a scratch prefix outside the source and build trees;
#   2. the package files and the headers are there, and no installed CMake file names
#      the source or the build tree;
#   3. drivers/reference is configured against that prefix alone (CMAKE_PREFIX_PATH, no
#      package registry), built, and its compile commands reach into neither tree;
#   4. the driver it built answers --help (exit 0) and a bad --rate (exit 2).
# Arguments: BUILD_DIR, SOURCE_DIR, GENERATOR, CXX_COMPILER. The scratch directory is
# removed on success and kept (its path printed) on failure.
cmake_minimum_required(VERSION 3.22)

string(RANDOM LENGTH 8 tag)
set(work "/tmp/roverlink_install_test_${tag}")
set(prefix "${work}/prefix")
set(driver_build "${work}/reference-build")
file(REMOVE_RECURSE "${work}")

function(fail message)
  message(FATAL_ERROR "install_test: ${message}\n(scratch directory kept: ${work})")
endfunction()

# Runs a command; fails with its output unless it exits with `want`.
function(run want)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(text "${out}${err}" PARENT_SCOPE)
  if(NOT rc STREQUAL "${want}")
    string(REPLACE ";" " " command "${ARGN}")
    fail("expected exit ${want} from\n  ${command}\ngot ${rc}:\n${out}${err}")
  endif()
endfunction()

function(expect_no_tree_paths file)
  file(READ "${file}" content)
  # The driver's own sources are in the source tree by nature; nothing else may be.
  string(REPLACE "${SOURCE_DIR}/drivers/reference" "" content "${content}")
  foreach(tree IN ITEMS "${SOURCE_DIR}" "${BUILD_DIR}")
    string(FIND "${content}" "${tree}" at)
    if(NOT at EQUAL -1)
      fail("${file} refers to ${tree}")
    endif()
  endforeach()
endfunction()

string(TIMESTAMP start "%s")
run(0 "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${prefix}")

foreach(f IN ITEMS
    lib/cmake/roverlink/roverlinkConfig.cmake
    lib/cmake/roverlink/roverlinkConfigVersion.cmake
    lib/cmake/roverlink/roverlinkTargets.cmake
    include/rover/hw/wire.hpp include/rover/hw/plant.hpp include/rover/idl/topics.hpp
    include/rover/dds/endpoint.hpp include/rover/dds/cli.hpp include/rover/common/status.hpp
    include/rover/model/geometry.hpp include/rover/idl/generated/rover_msgsPubSubTypes.h
    lib/librover_hw_wire.a lib/librover_dds.a lib/librover_idl.a lib/librover_common.a)
  if(NOT EXISTS "${prefix}/${f}")
    fail("not installed: ${f}")
  endif()
endforeach()
file(GLOB package_files "${prefix}/lib/cmake/roverlink/*.cmake")
foreach(f IN LISTS package_files)
  expect_no_tree_paths("${f}")
endforeach()

run(0 "${CMAKE_COMMAND}" -S "${SOURCE_DIR}/drivers/reference" -B "${driver_build}" -G "${GENERATOR}"
    "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}" "-DCMAKE_PREFIX_PATH=${prefix}"
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_EXPORT_COMPILE_COMMANDS=ON
    # No optimisation, no debug information: the test is that it builds, and a plain
    # compile of the DDS headers is the fastest.
    -DCMAKE_BUILD_TYPE=None)
run(0 "${CMAKE_COMMAND}" --build "${driver_build}" -j 2)
expect_no_tree_paths("${driver_build}/compile_commands.json")

set(driver "${driver_build}/bin/rover-reference-driver")
run(0 "${driver}" --help)
foreach(flag --vehicle-id --rate --duration --domain --network)
  string(FIND "${text}" "${flag}" at)
  if(at EQUAL -1)
    fail("--help does not mention ${flag}:\n${text}")
  endif()
endforeach()
run(2 "${driver}" --rate 0)

string(TIMESTAMP end "%s")
math(EXPR seconds "${end} - ${start}")
message(STATUS "install_test: installed, built out of tree and ran in ${seconds} s")
file(REMOVE_RECURSE "${work}")
