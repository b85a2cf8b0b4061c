# aquafel::render — PNG figures of lake maps (fields, zones, panels) drawn with cairo.
# cairo is a PRIVATE dependency: the public header does not include it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

add_library(aquafel_render
  src/canvas.cpp
  src/colormap.cpp
  src/field.cpp
  src/overlays.cpp
  src/zones.cpp
)
add_library(aquafel::render ALIAS aquafel_render)
target_include_directories(aquafel_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(aquafel_render PUBLIC aquafel::core PRIVATE PkgConfig::CAIRO aquafel::warnings)
