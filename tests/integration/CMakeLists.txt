# DDS adapter tests. dds_convert_test: conversions only, no sockets (label "unit").
# dds_loopback_test: participants on 127.0.0.1 / shared memory only, one DDS domain per test
# (101-110), bounded waits (label "integration").
if(NOT TARGET aquafel::dds)
  return()
endif()

add_executable(aquafel_dds_convert_tests dds_convert_test.cpp)
find_package(ZLIB REQUIRED)
target_link_libraries(aquafel_dds_convert_tests PRIVATE aquafel::dds ZLIB::ZLIB GTest::gtest_main aquafel::warnings)
gtest_discover_tests(aquafel_dds_convert_tests
  PROPERTIES LABELS unit TIMEOUT 60
  DISCOVERY_TIMEOUT 30)

# The topic table and the NavSatFix conversion (no sockets, label "unit").
add_executable(aquafel_dds_topics_tests dds_topics_test.cpp)
target_link_libraries(aquafel_dds_topics_tests PRIVATE aquafel::dds aquafel::io GTest::gtest_main aquafel::warnings)
target_compile_definitions(aquafel_dds_topics_tests PRIVATE AQUAFEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(aquafel_dds_topics_tests
  PROPERTIES LABELS unit TIMEOUT 60
  DISCOVERY_TIMEOUT 30)

# The radio transport's wire accounting and handshake parsing (no sockets, label "unit").
add_executable(aquafel_dds_radio_tests dds_radio_test.cpp)
target_link_libraries(aquafel_dds_radio_tests PRIVATE aquafel::dds GTest::gtest_main aquafel::warnings)
target_include_directories(aquafel_dds_radio_tests PRIVATE ${PROJECT_SOURCE_DIR}/common/dds/src)
gtest_discover_tests(aquafel_dds_radio_tests
  PROPERTIES LABELS unit TIMEOUT 60
  DISCOVERY_TIMEOUT 30)

add_executable(aquafel_dds_loopback_tests dds_loopback_test.cpp)
target_link_libraries(aquafel_dds_loopback_tests PRIVATE aquafel::dds GTest::gtest_main aquafel::warnings)
gtest_discover_tests(aquafel_dds_loopback_tests
  PROPERTIES LABELS integration TIMEOUT 60 ENVIRONMENT "SKIP_DEFAULT_XML_FILE=1"
  DISCOVERY_TIMEOUT 30)

# DDS Security with real certificates (aquafel-pki), domains 80-85 (label "integration").
if(TARGET aquafel-pki)
  add_executable(aquafel_dds_security_tests dds_security_test.cpp)
  find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)
  target_link_libraries(aquafel_dds_security_tests PRIVATE aquafel::dds OpenSSL::Crypto GTest::gtest_main aquafel::warnings)
  target_compile_definitions(aquafel_dds_security_tests PRIVATE AQUAFEL_PKI_EXE="$<TARGET_FILE:aquafel-pki>")
  add_dependencies(aquafel_dds_security_tests aquafel-pki)
  gtest_discover_tests(aquafel_dds_security_tests
    PROPERTIES LABELS integration TIMEOUT 120 ENVIRONMENT "SKIP_DEFAULT_XML_FILE=1"
    DISCOVERY_TIMEOUT 30)

  # ROS 2 naming: plain Fast DDS readers with ROS 2 names and types read the fleet's writers,
  # unsecured and secured (domains 200-209, label "integration").
  add_executable(aquafel_dds_ros2_tests dds_ros2_test.cpp)
  target_link_libraries(aquafel_dds_ros2_tests PRIVATE aquafel::dds aquafel::io GTest::gtest_main aquafel::warnings)
  target_compile_definitions(aquafel_dds_ros2_tests PRIVATE AQUAFEL_PKI_EXE="$<TARGET_FILE:aquafel-pki>"
                             AQUAFEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(aquafel_dds_ros2_tests aquafel-pki)
  gtest_discover_tests(aquafel_dds_ros2_tests
    PROPERTIES LABELS integration TIMEOUT 120 ENVIRONMENT "SKIP_DEFAULT_XML_FILE=1"
    DISCOVERY_TIMEOUT 30)
endif()
