# Benchmarks: executables, not tests (they time things). Core only.
add_executable(aquafel_gp_bench gp_bench.cpp)
target_link_libraries(aquafel_gp_bench PRIVATE aquafel::core aquafel::warnings)
add_executable(aquafel_gp_accuracy gp_accuracy.cpp)
target_link_libraries(aquafel_gp_accuracy PRIVATE aquafel::core aquafel::io aquafel::warnings)
