find_package(PkgConfig REQUIRED)
pkg_check_modules(GPS REQUIRED IMPORTED_TARGET libgps)
add_executable(aquafel-vehicle main.cpp vehicle_app.cpp onboard.cpp)
target_link_libraries(aquafel-vehicle PRIVATE aquafel::app PkgConfig::GPS aquafel::warnings)
install(TARGETS aquafel-vehicle RUNTIME DESTINATION bin COMPONENT vehicle)
# Onboard deployment (the aquafel-vehicle Debian package): config, defaults, systemd unit, map.
install(FILES packaging/vehicle.yaml DESTINATION /etc/aquafel COMPONENT vehicle)
# The boat's DDS Security identity goes into /etc/aquafel/pki (aquafel-pki export).
install(FILES packaging/pki-README DESTINATION /etc/aquafel/pki RENAME README COMPONENT vehicle)
install(FILES packaging/default DESTINATION /etc/default RENAME aquafel-vehicle COMPONENT vehicle)
install(FILES packaging/aquafel-vehicle.service DESTINATION lib/systemd/system COMPONENT vehicle)
install(FILES ${PROJECT_SOURCE_DIR}/scenarios/maps/ypacarai.geojson DESTINATION share/aquafel/scenarios/maps
        COMPONENT vehicle)
install(FILES README.md DESTINATION share/doc/aquafel-vehicle COMPONENT vehicle)
