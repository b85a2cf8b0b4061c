# Benchmarks: executables, not tests (they time things). Core only.
add_executable(aquafel_gp_bench gp_bench.cpp)
target_link_libraries(aquafel_gp_bench PRIVATE aquafel::core aquafel::warnings)
add_executable(aquafel_gp_accuracy gp_accuracy.cpp)
target_link_libraries(aquafel_gp_accuracy PRIVATE aquafel::core aquafel::io aquafel::warnings)
find_package(PkgConfig REQUIRED)
pkg_check_modules(BENCH_CAIRO REQUIRED IMPORTED_TARGET cairo)
add_executable(aquafel_bench_plot bench_plot.cpp)
target_link_libraries(aquafel_bench_plot PRIVATE PkgConfig::BENCH_CAIRO aquafel::warnings)
