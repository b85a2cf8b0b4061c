add_executable(aquafel-server main.cpp server_app.cpp)
target_link_libraries(aquafel-server PRIVATE aquafel::app aquafel::warnings)
install(TARGETS aquafel-server RUNTIME DESTINATION bin)
