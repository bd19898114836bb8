# rover_target_warnings(<target>): the project's warning set on one of our own targets.
# Generated code (fastddsgen) and third-party headers do not get these flags.
function(rover_target_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual -Wnull-dereference
    -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
  if(ROVERLINK_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
