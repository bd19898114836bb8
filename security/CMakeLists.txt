# rover::security: the DDS Security keystore (create, verify) on OpenSSL's libcrypto.
# Files only, no DDS: rover::dds uses it to check an enclave before a participant
# is created (Enforce), rover-keystore to make one.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)

add_library(rover_security src/keystore.cpp src/keystore_openssl.cpp src/keystore_xml.cpp)
add_library(rover::security ALIAS rover_security)
target_include_directories(rover_security PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>")
target_link_libraries(rover_security PUBLIC rover::common PRIVATE OpenSSL::Crypto)
rover_target_warnings(rover_security)
# In the package because the static rover::dds links it (cmake/RoverInstall.cmake).
rover_install_targets(rover_security)
rover_install_headers(include)

add_executable(rover_keystore app/src/main.cpp)
target_link_libraries(rover_keystore PRIVATE rover::security rover::cli_config CLI11::CLI11)
set_target_properties(rover_keystore PROPERTIES OUTPUT_NAME rover-keystore
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
rover_target_warnings(rover_keystore)

rover_cc_test(NAME security_test
  SOURCES test/keystore_test.cpp
  LIBS rover::security)
