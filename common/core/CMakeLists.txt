# aquafel::core — everything that decides anything. Depends on Eigen only: no DDS, logging,
# YAML/JSON, files, clocks or threads (checked by tests/check_core_deps.sh).
add_library(aquafel_core
  src/map.cpp
  src/polygon.cpp
  src/gp.cpp
  src/truth.cpp
  src/water_keeper.cpp
  src/zones.cpp
  src/metrics.cpp
  src/fusion.cpp
  src/mission.cpp
  src/capacity.cpp
  src/random.cpp
  src/vehicle_agent.cpp
  src/learner.cpp
  src/swarm_guide.cpp
  src/zone_node.cpp
  src/server.cpp
  src/simulator.cpp
  src/protocol.cpp
  src/codec.cpp
  src/bus.cpp
  src/server_role.cpp
  src/node_role.cpp
  src/vehicle_role.cpp
)
add_library(aquafel::core ALIAS aquafel_core)
target_include_directories(aquafel_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(aquafel_core PUBLIC Eigen3::Eigen PRIVATE aquafel::warnings)
