# Debian splits OpenCV into per-module -dev packages; only the meta package
# libopencv-dev (which pulls VTK, Qt and every module) ships OpenCVConfig.cmake.
# We install just the modules we link and import them here as OpenCV::<module>.
find_path(ROVER_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(module IN ITEMS core imgproc imgcodecs videoio)
  find_library(ROVER_OPENCV_${module}_LIBRARY opencv_${module} REQUIRED)
  if(NOT TARGET OpenCV::${module})
    add_library(OpenCV::${module} UNKNOWN IMPORTED)
    set_target_properties(OpenCV::${module} PROPERTIES
      IMPORTED_LOCATION "${ROVER_OPENCV_${module}_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${ROVER_OPENCV_INCLUDE_DIR}")
  endif()
endforeach()
message(STATUS "OpenCV modules: ${ROVER_OPENCV_INCLUDE_DIR} (core imgproc imgcodecs videoio)")
