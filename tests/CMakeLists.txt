# Unit tests: the core only, no sockets, no sleeps (label "unit").
add_executable(aquafel_core_tests
  unit/polygon_test.cpp
  unit/roles_test.cpp
  unit/gp_test.cpp
  unit/gmrf_test.cpp
  unit/truth_test.cpp
  unit/zones_test.cpp
  unit/water_keeper_test.cpp
  unit/land_route_test.cpp
  unit/planner_test.cpp
  unit/metrics_test.cpp
  unit/random_test.cpp
  unit/faults_test.cpp
  unit/capacity_test.cpp
  unit/admission_test.cpp
  unit/model_encoding_test.cpp
  unit/parameters_test.cpp
)
target_link_libraries(aquafel_core_tests PRIVATE aquafel::core GTest::gtest_main aquafel::warnings)
gtest_discover_tests(aquafel_core_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 30)

if(AQUAFEL_BUILD_APPS)
  add_executable(aquafel_io_tests
    unit/geojson_test.cpp
    unit/island_lake_test.cpp
    unit/render_test.cpp
    unit/formats_test.cpp
    unit/mission_params_test.cpp
    unit/gis_test.cpp
    unit/statistics_test.cpp
  )
  find_package(GDAL 3 REQUIRED)
  target_link_libraries(aquafel_io_tests PRIVATE aquafel::io aquafel::render aquafel::eval GDAL::GDAL GTest::gtest_main aquafel::warnings)
  target_compile_definitions(aquafel_io_tests PRIVATE AQUAFEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(aquafel_io_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 30)

  # The executables' support: command lines (parsing only), file descriptors (one local UDP socket).
  add_executable(aquafel_cli_tests unit/cli_test.cpp)
  target_link_libraries(aquafel_cli_tests PRIVATE aquafel::app aquafel_run_options aquafel_experiment_lib
                        GTest::gtest_main aquafel::warnings)
  gtest_discover_tests(aquafel_cli_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 30)
endif()

# The core's dependency boundary, enforced (STYLE: "enforce the core/edge boundary").
add_test(NAME CoreHasNoEdgeIncludes
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_core_deps.sh ${PROJECT_SOURCE_DIR}/common/core)
set_tests_properties(CoreHasNoEdgeIncludes PROPERTIES LABELS unit)
add_subdirectory(integration)
if(AQUAFEL_BUILD_APPS)
  find_package(nlohmann_json 3 REQUIRED)
  add_subdirectory(system)
endif()
add_subdirectory(bench)
