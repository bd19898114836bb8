# Named sanitizer builds: -DROVERLINK_SANITIZE=address (ASan + UBSan) or =thread (TSan).
# Applied globally so that generated code and our libraries agree on the runtime.
#
# Build type "Sanitize" (scripts/build.sh picks it with SANITIZE=...): -O1 -g1, asserts on.
# Instrumented -O2 -g (RelWithDebInfo) compiled the estimator's Eigen code 3.6x slower
# than -O1 -g1 (864 s vs 238 s for estimator.cpp on the loaded 2-core machine), which
# is what keeps CI's sanitizer pass affordable; -O1 still inlines enough for the
# multi-process tests' real-time loops, and -g1 keeps file:line in the reports.
set(CMAKE_CXX_FLAGS_SANITIZE "-O1 -g1" CACHE STRING "C++ flags of the Sanitize build type")
set(CMAKE_C_FLAGS_SANITIZE "-O1 -g1" CACHE STRING "C flags of the Sanitize build type")
if(ROVERLINK_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(ROVERLINK_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(NOT ROVERLINK_SANITIZE STREQUAL "")
  message(FATAL_ERROR "ROVERLINK_SANITIZE must be empty, 'address' or 'thread', got '${ROVERLINK_SANITIZE}'")
endif()
