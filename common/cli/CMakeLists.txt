# aquafel::cli — the executables' command lines on CLI11 (header-only, libcli11-dev): one way to
# turn a parse into an exit code (0 after --help, 2 on bad usage naming the option).
find_package(CLI11 REQUIRED)
add_library(aquafel_cli INTERFACE)
add_library(aquafel::cli ALIAS aquafel_cli)
target_include_directories(aquafel_cli INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(aquafel_cli INTERFACE CLI11::CLI11)
