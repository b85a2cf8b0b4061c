# aquafel::io — file formats: map CSV / GeoJSON, ground truths JSONL, scenarios YAML, results JSON,
# GIS output (GeoTIFF, GeoJSON) and the lon/lat projection, both through GDAL (PROJ).
find_package(nlohmann_json 3 REQUIRED)
find_package(GDAL 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
add_library(aquafel_io
  src/geojson.cpp
  src/formats.cpp
  src/scenario.cpp
  src/mission_params.cpp
  src/geo.cpp
  src/gis.cpp
)
add_library(aquafel::io ALIAS aquafel_io)
target_include_directories(aquafel_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(aquafel_io PUBLIC aquafel::core PRIVATE nlohmann_json::nlohmann_json yaml-cpp GDAL::GDAL aquafel::warnings)
