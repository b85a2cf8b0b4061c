# Unit tests: the core only, no sockets, no sleeps (label "unit").
add_executable(aquafel_core_tests
  unit/polygon_test.cpp
)
target_link_libraries(aquafel_core_tests PRIVATE aquafel::core GTest::gtest_main aquafel::warnings)
gtest_discover_tests(aquafel_core_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 30)

if(AQUAFEL_BUILD_APPS)
  add_executable(aquafel_io_tests
    unit/geojson_test.cpp
    unit/render_test.cpp
  )
  target_link_libraries(aquafel_io_tests PRIVATE aquafel::io aquafel::render GTest::gtest_main aquafel::warnings)
  target_compile_definitions(aquafel_io_tests PRIVATE AQUAFEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(aquafel_io_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 30)
endif()
