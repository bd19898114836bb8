# roverlink as an installable CMake package, so that drivers build out of tree:
#
#   cmake --install build --prefix P
#   find_package(roverlink REQUIRED)   # with CMAKE_PREFIX_PATH=P: rover::hw, rover::dds, ...
#
# Every library installs itself next to its definition with rover_install_targets();
# they all join one export set, roverlinkTargets, which the top level installs once
# (rover_install_package) with the namespace rover:: and the package files
# P/lib/cmake/roverlink/roverlink{Config,ConfigVersion,Targets}.cmake. Libraries are
# static (the project's default), so the package also carries what they link privately
# (rover::security, OpenSSL) and its Config finds those dependencies
# (cmake/roverlinkConfig.cmake.in).
#
# Adding a library to the package is one line after its definition, e.g.
#   rover_install_targets(rover_vehicle_core)       # exported as rover::vehicle_core
# which needs its include directories as $<BUILD_INTERFACE:...> (the install tree's
# include/ is added here) and every target it links in the package too.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(ROVERLINK_EXPORT_SET roverlinkTargets)
set(ROVERLINK_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/roverlink")

# rover_install_targets(<target>...): installs each library (static archive, nothing for
# an interface library) into the export set under the name rover::<target without
# "rover_">, the same name as its in-tree alias, and points its users at the install
# tree's include/. Headers are installed per directory (rover_install_headers), since
# several targets share one include/ tree.
function(rover_install_targets)
  foreach(target IN LISTS ARGN)
    string(REGEX REPLACE "^rover_" "" export_name "${target}")
    set_target_properties(${target} PROPERTIES EXPORT_NAME "${export_name}")
    target_include_directories(${target} INTERFACE "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
    # The headers are C++17: a project that links them gets it without asking.
    target_compile_features(${target} INTERFACE cxx_std_17)
    install(TARGETS ${target} EXPORT ${ROVERLINK_EXPORT_SET}
      ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}"
      LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}"
      RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
  endforeach()
endfunction()

# rover_install_headers(<dir>): the public headers under <dir> (an include/ tree, e.g.
# rover/hw/*.hpp) into the install tree's include/.
function(rover_install_headers dir)
  install(DIRECTORY "${dir}/" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}"
    FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h")
endfunction()

# rover_install_package(): once, at the top level after every library: the export set's
# targets file, the Config (which finds the dependencies first) and the version file.
function(rover_install_package)
  install(EXPORT ${ROVERLINK_EXPORT_SET}
    NAMESPACE rover::
    FILE roverlinkTargets.cmake
    DESTINATION "${ROVERLINK_INSTALL_CMAKEDIR}")
  configure_package_config_file(
    "${PROJECT_SOURCE_DIR}/cmake/roverlinkConfig.cmake.in"
    "${PROJECT_BINARY_DIR}/roverlinkConfig.cmake"
    INSTALL_DESTINATION "${ROVERLINK_INSTALL_CMAKEDIR}")
  # 0.x: a minor version may change the contract, so only the same minor matches.
  write_basic_package_version_file("${PROJECT_BINARY_DIR}/roverlinkConfigVersion.cmake"
    VERSION "${PROJECT_VERSION}"
    COMPATIBILITY SameMinorVersion)
  install(FILES
    "${PROJECT_BINARY_DIR}/roverlinkConfig.cmake"
    "${PROJECT_BINARY_DIR}/roverlinkConfigVersion.cmake"
    DESTINATION "${ROVERLINK_INSTALL_CMAKEDIR}")
endfunction()
