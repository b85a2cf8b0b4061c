add_executable(aquafel-vehicle main.cpp vehicle_app.cpp)
target_link_libraries(aquafel-vehicle PRIVATE aquafel::app aquafel::warnings)
install(TARGETS aquafel-vehicle RUNTIME DESTINATION bin)
