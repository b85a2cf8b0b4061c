add_executable(aquafel-node main.cpp node_app.cpp)
target_link_libraries(aquafel-node PRIVATE aquafel::app aquafel::warnings)
install(TARGETS aquafel-node RUNTIME DESTINATION bin)
