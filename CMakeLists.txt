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
