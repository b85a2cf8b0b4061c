# aquafel::core — everything that decides anything. Depends on Eigen and SuiteSparse's CHOLMOD
# (the sparse GP backend) only: no DDS, logging, YAML/JSON, files, clocks or threads (checked by
# tests/check_core_deps.sh).
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
add_library(aquafel_core
  src/map.cpp
  src/polygon.cpp
  src/gp.cpp
  src/gmrf.cpp
  src/selected_inverse.cpp
  src/truth.cpp
  src/water_keeper.cpp
  src/land_route.cpp
  src/zones.cpp
  src/metrics.cpp
  src/fusion.cpp
  src/model_encoding.cpp
  src/mission.cpp
  src/capacity.cpp
  src/random.cpp
  src/vehicle_agent.cpp
  src/learner.cpp
  src/parameters.cpp
  src/swarm_guide.cpp
  src/admission.cpp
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
# CHOLMOD stays private: no public header includes cholmod.h.
target_include_directories(aquafel_core PRIVATE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(aquafel_core PUBLIC Eigen3::Eigen PRIVATE ${CHOLMOD_LIBRARY} aquafel::warnings)
