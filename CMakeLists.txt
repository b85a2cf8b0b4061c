cmake_minimum_required(VERSION 3.20)
project(aquafel VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

option(AQUAFEL_BUILD_TESTS "Build the test suite" ON)
option(AQUAFEL_BUILD_APPS "Build tools and executables (need yaml-cpp, nlohmann-json, cairo)" ON)
option(AQUAFEL_NATIVE "Optimise for the build machine (-march=native)" OFF)

# Warnings live on one interface target that every project target links.
add_library(aquafel_warnings INTERFACE)
add_library(aquafel::warnings ALIAS aquafel_warnings)
target_compile_options(aquafel_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion)
if(AQUAFEL_NATIVE)
  add_compile_options(-march=native)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

if(AQUAFEL_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

add_subdirectory(common)
if(AQUAFEL_BUILD_APPS)
  add_subdirectory(server)
  add_subdirectory(node)
  add_subdirectory(vehicle)
  add_subdirectory(tools)
endif()
if(AQUAFEL_BUILD_TESTS)
  add_subdirectory(tests)
endif()

# Data the executables use at run time (the container image's working folder).
install(DIRECTORY scenarios DESTINATION share/aquafel)
install(FILES docker/dds-containers.xml DESTINATION share/aquafel/docker)

# Debian packages: `cpack -G DEB` in the build folder. aquafel-vehicle (the onboard agent, its
# config under /etc/aquafel and its systemd unit) and aquafel (everything else).
set(CPACK_PACKAGE_NAME aquafel)
set(CPACK_PACKAGE_VENDOR "aquafel developers")
set(CPACK_PACKAGE_CONTACT "aquafel developers <aquafel@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Water-quality monitoring with ASV fleets (AquaFeL-PSO over DDS)")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_VEHICLE_PACKAGE_NAME aquafel-vehicle)
set(CPACK_DEBIAN_VEHICLE_PACKAGE_SECTION science)
set(CPACK_DEBIAN_VEHICLE_DESCRIPTION "aquafel vehicle agent: onboard role of the AquaFeL-PSO monitoring service")
set(CPACK_DEBIAN_UNSPECIFIED_PACKAGE_NAME aquafel)
set(CPACK_DEBIAN_VEHICLE_PACKAGE_CONTROL_EXTRA "")
include(CPack)
