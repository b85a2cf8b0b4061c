# aquafel::dds — the DDS adapter: transport profiles, participant / writer / reader RAII, the
# topic + QoS registry, traffic counters and the core <-> IDL conversions. Fast DDS headers stay
# in src/ (participant.cpp, endpoint.cpp); the public headers are light.
if(NOT TARGET aquafel_idl)
  add_subdirectory(${PROJECT_SOURCE_DIR}/idl ${PROJECT_BINARY_DIR}/idl)
endif()

add_library(aquafel_dds
  src/bus.cpp
  src/convert.cpp
  src/endpoint.cpp
  src/fix.cpp
  src/participant.cpp
  src/radio_transport.cpp
  src/security.cpp
  src/topics.cpp
  src/traffic.cpp
)
add_library(aquafel::dds ALIAS aquafel_dds)
target_include_directories(aquafel_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)
find_package(ZLIB REQUIRED)  # deflate of zone model grids (convert.cpp); the core stays zlib-free
target_link_libraries(aquafel_dds PUBLIC aquafel::core aquafel::idl PRIVATE OpenSSL::Crypto ZLIB::ZLIB aquafel::warnings)
