# aquafel::app — support for the executables: role command line, logging, result files.
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_library(aquafel_app
  src/role_options.cpp
  src/results.cpp
  src/id_claim.cpp
  src/role_run.cpp
  src/journal_file.cpp
  src/unique_fd.cpp
)
add_library(aquafel::app ALIAS aquafel_app)
target_include_directories(aquafel_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(aquafel_app PUBLIC aquafel::io aquafel::dds aquafel::cli spdlog::spdlog
                      PRIVATE nlohmann_json::nlohmann_json aquafel::warnings)
