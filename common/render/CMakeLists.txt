# aquafel::render — PNG figures with cairo (placeholder until written).
add_library(aquafel_render INTERFACE)
add_library(aquafel::render ALIAS aquafel_render)
