# Tools: the experiment runner (paper tables) and the scenario runner.
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(aquafel_experiment_lib
  experiment/experiment.cpp
  experiment/report.cpp
  experiment/options.cpp
  experiment/progress.cpp
)
target_include_directories(aquafel_experiment_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(aquafel_experiment_lib PUBLIC aquafel::core aquafel::io aquafel::render aquafel::eval
                      nlohmann_json::nlohmann_json Threads::Threads aquafel::cli PRIVATE aquafel::warnings)

add_executable(aquafel-experiment experiment/main.cpp)
target_link_libraries(aquafel-experiment PRIVATE aquafel_experiment_lib aquafel::cli aquafel::warnings)
target_compile_definitions(aquafel-experiment PRIVATE AQUAFEL_DEFAULT_MAP="${PROJECT_SOURCE_DIR}/scenarios/maps/ypacarai.geojson")

add_library(aquafel_run_options run/options.cpp)
target_include_directories(aquafel_run_options PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(aquafel_run_options PUBLIC aquafel::cli PRIVATE aquafel::warnings)

add_executable(aquafel-run run/main.cpp run/launcher.cpp run/netns.cpp run/faults.cpp run/collect.cpp run/wire_rates.cpp
               run/node_starter.cpp run/model_report.cpp)
target_link_libraries(aquafel-run PRIVATE aquafel_experiment_lib aquafel_run_options aquafel::app aquafel::warnings)
add_dependencies(aquafel-run aquafel-server aquafel-node aquafel-vehicle aquafel-pki)
install(TARGETS aquafel-run aquafel-experiment RUNTIME DESTINATION bin)

# The fleet's PKI for DDS Security (drives the openssl command line).
add_executable(aquafel-pki pki/main.cpp)
target_link_libraries(aquafel-pki PRIVATE aquafel::dds aquafel::cli Threads::Threads aquafel::warnings)
install(TARGETS aquafel-pki RUNTIME DESTINATION bin)
