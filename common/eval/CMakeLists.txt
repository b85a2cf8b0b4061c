# aquafel::eval — statistics of experiment results (the tables' mean, spread and confidence
# intervals). Outside the core: it uses Boost.Math (header-only, Debian libboost-dev) for the
# Student-t quantile.
find_package(Boost 1.74 REQUIRED)
add_library(aquafel_eval src/statistics.cpp)
add_library(aquafel::eval ALIAS aquafel_eval)
target_include_directories(aquafel_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(aquafel_eval PRIVATE Boost::headers aquafel::warnings)
