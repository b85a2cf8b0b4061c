# System tests (label "system"): whole scenarios through aquafel-run, as separate processes over
# DDS on loopback (and, as root, in network namespaces the runner creates and removes).
add_executable(aquafel_system_tests system_test.cpp)
target_link_libraries(aquafel_system_tests PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(aquafel_system_tests PRIVATE AQUAFEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           AQUAFEL_BINARY_DIR="${PROJECT_BINARY_DIR}")
add_dependencies(aquafel_system_tests aquafel-run aquafel-server aquafel-node aquafel-vehicle aquafel-experiment
                 aquafel-pki aquafel-intruder)
# The security tests' attacker (not installed).
add_executable(aquafel-intruder intruder.cpp)
target_link_libraries(aquafel-intruder PRIVATE aquafel::dds aquafel::io aquafel::warnings)
gtest_discover_tests(aquafel_system_tests PROPERTIES LABELS system TIMEOUT 300
                     ENVIRONMENT "SKIP_DEFAULT_XML_FILE=1" DISCOVERY_TIMEOUT 30)

add_test(NAME VehiclePackageInstallsAndItsUnitVerifies
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(VehiclePackageInstallsAndItsUnitVerifies PROPERTIES LABELS system TIMEOUT 300)

foreach(case failsafe replay multireplay gpsd autoid sigterm server-gone)
  add_test(NAME Onboard.${case} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/onboard_test.sh ${PROJECT_BINARY_DIR}
                                        ${PROJECT_SOURCE_DIR} ${case})
  set_tests_properties(Onboard.${case} PROPERTIES LABELS system TIMEOUT 120)
endforeach()

# The fleet in real containers (issue 14): a private dockerd, the image built without a registry
# (cached in /var/lib/aquafel-docker), docker-compose up of docker/compose.yaml; skipped (77)
# only where Docker cannot run. One engine at a time: the two cases share a resource lock.
foreach(case mission kill)
  add_test(NAME Containers.compose_${case} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/container_test.sh
                                                   ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${case})
  set_tests_properties(Containers.compose_${case} PROPERTIES LABELS system TIMEOUT 600 SKIP_RETURN_CODE 77
                       RESOURCE_LOCK aquafel-docker)
endforeach()
