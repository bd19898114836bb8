# ROVERLINK_LINKER: the linker for every executable and shared library. "auto" (the
# default) takes mold, else lld, else the toolchain's default (GNU ld); "default"
# keeps GNU ld; "mold" / "lld" / "gold" insist on one. Linking dozens of test
# executables with full debug information is a large share of a fresh build on two
# cores, and mold and lld link in parallel where GNU ld does not.
include(CheckLinkerFlag)
set(ROVERLINK_LINKER "auto" CACHE STRING "Linker: auto, default, mold, lld or gold")
set(rover_linker_choice "")
if(ROVERLINK_LINKER STREQUAL "auto")
  foreach(candidate mold lld)
    check_linker_flag(CXX "-fuse-ld=${candidate}" ROVERLINK_HAVE_LD_${candidate})
    if(ROVERLINK_HAVE_LD_${candidate})
      set(rover_linker_choice ${candidate})
      break()
    endif()
  endforeach()
elseif(NOT ROVERLINK_LINKER STREQUAL "default")
  check_linker_flag(CXX "-fuse-ld=${ROVERLINK_LINKER}" ROVERLINK_HAVE_LD_${ROVERLINK_LINKER})
  if(NOT ROVERLINK_HAVE_LD_${ROVERLINK_LINKER})
    message(FATAL_ERROR "ROVERLINK_LINKER=${ROVERLINK_LINKER}: the compiler cannot link with -fuse-ld=${ROVERLINK_LINKER} (is the package installed? scripts/setup.sh)")
  endif()
  set(rover_linker_choice ${ROVERLINK_LINKER})
endif()
if(rover_linker_choice)
  add_link_options("-fuse-ld=${rover_linker_choice}")
  message(STATUS "roverlink: linking with ${rover_linker_choice}")
else()
  message(STATUS "roverlink: linking with the toolchain's default linker")
endif()
