# Benchmarks: executables, not tests (they time things or measure). Core only, but model_bytes.
add_executable(aquafel_gp_bench gp_bench.cpp)
target_link_libraries(aquafel_gp_bench PRIVATE aquafel::core aquafel::warnings)

# Compact zone models (issue 10 goal 4): lake MSE and serialized ModelGrid bytes per encoding.
if(TARGET aquafel::dds AND TARGET aquafel_experiment_lib)
  add_executable(aquafel_model_bytes model_bytes.cpp)
  target_link_libraries(aquafel_model_bytes PRIVATE aquafel::dds aquafel_experiment_lib aquafel::warnings)
endif()

add_executable(aquafel_gp_accuracy gp_accuracy.cpp)
target_link_libraries(aquafel_gp_accuracy PRIVATE aquafel::core aquafel::io aquafel::warnings)
find_package(PkgConfig REQUIRED)
pkg_check_modules(BENCH_CAIRO REQUIRED IMPORTED_TARGET cairo)
add_executable(aquafel_bench_plot bench_plot.cpp)
target_link_libraries(aquafel_bench_plot PRIVATE PkgConfig::BENCH_CAIRO aquafel::warnings)

# The federated/centralized trade-off study's plot (tools/tradeoff_study.py, issue 10).
add_executable(aquafel_study_plot study_plot.cpp)
target_link_libraries(aquafel_study_plot PRIVATE PkgConfig::BENCH_CAIRO aquafel::warnings)
