# Named sanitizer builds: -DROVERLINK_SANITIZE=address (ASan + UBSan) or =thread (TSan).
# Applied globally so that generated code and our libraries agree on the runtime.
#
# Build type "Sanitize" (scripts/build.sh picks it with SANITIZE=...): -O1 -g1 -DNDEBUG
# for our code and the DDS layer (-O1 keeps the instrumented build affordable, -g1
# keeps file:line in the reports; NDEBUG as in the normal build, so that Eigen's
# per-coefficient asserts do not dominate the instrumented math), -O2 for the math
# libraries (rover_sanitize_optimize below).
# project() already created CMAKE_<LANG>_FLAGS_SANITIZE, empty, in the cache (CMake
# initializes the flags of the current build type from CMAKE_<LANG>_FLAGS_<TYPE>_INIT),
# so a plain set(... CACHE) would not take effect and the Sanitize build would compile
# at -O0 without debug information. An empty value is filled in here; a value given
# with -D stays.
foreach(lang C CXX)
  if(NOT CMAKE_${lang}_FLAGS_SANITIZE)
    set(CMAKE_${lang}_FLAGS_SANITIZE "-O1 -g1 -DNDEBUG" CACHE STRING "${lang} flags of the Sanitize build type" FORCE)
  endif()
endforeach()
if(ROVERLINK_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  set(ROVERLINK_TEST_TIMEOUT_SCALE 3)  # rover_cc_test: every test's TIMEOUT times this
elseif(ROVERLINK_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
  set(ROVERLINK_TEST_TIMEOUT_SCALE 5)
elseif(NOT ROVERLINK_SANITIZE STREQUAL "")
  message(FATAL_ERROR "ROVERLINK_SANITIZE must be empty, 'address' or 'thread', got '${ROVERLINK_SANITIZE}'")
endif()

# rover_sanitize_optimize(<dir>...): in a sanitizer build, every target defined in these
# source directories compiles at -O2 instead of the Sanitize type's -O1. Instrumented
# Eigen code lives on inlining: unoptimized, a simulator-driven estimator test spends
# its time across Eigen's small accessors (data(), cols(), packet ops), and GCC inlines
# those fully only from -O2 (-finline-small-functions); the cost either way is in
# docs/BENCHMARKS.md "Estimator tests under ASan + UBSan". The vehicle's real-time loop
# runs this code in the multi-process tests, so the fixed-size math libraries and their
# tests get -O2; the DDS code and the rest stay at -O1.
function(rover_sanitize_optimize)
  if(ROVERLINK_SANITIZE STREQUAL "")
    return()
  endif()
  foreach(dir IN LISTS ARGN)
    get_property(targets DIRECTORY "${dir}" PROPERTY BUILDSYSTEM_TARGETS)
    foreach(t IN LISTS targets)
      get_target_property(type ${t} TYPE)
      if(type MATCHES "^(STATIC_LIBRARY|SHARED_LIBRARY|OBJECT_LIBRARY|EXECUTABLE)$")
        target_compile_options(${t} PRIVATE -O2)
      endif()
    endforeach()
  endforeach()
endfunction()
