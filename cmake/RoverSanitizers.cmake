# Named sanitizer builds: -DROVERLINK_SANITIZE=address (ASan + UBSan) or =thread (TSan).
# Applied globally so that generated code and our libraries agree on the runtime.
if(ROVERLINK_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(ROVERLINK_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(NOT ROVERLINK_SANITIZE STREQUAL "")
  message(FATAL_ERROR "ROVERLINK_SANITIZE must be empty, 'address' or 'thread', got '${ROVERLINK_SANITIZE}'")
endif()
