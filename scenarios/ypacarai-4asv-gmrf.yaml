# The sparse GP backend (issue 11) on the project's Ypacarai outline at 100 m: AquaFeL federated,
# 4 ASVs, 5 km exploration + 5 km exploitation; the GMRF's defaults (alpha 4, ranges up to
# 4 length_scale_max, the cell lattice itself at this size, 10 cells of lattice beyond the shore)
# with an ML-II refit after every 10 % more samples. CI's small GMRF scenario (tests/system: GmrfScenario).
name: ypacarai-4asv-gmrf
map: maps/ypacarai.geojson
cell_size_m: 100
vehicles: 4
planner: aquafel_federated
profile: improved
distances_km: {exploration: 5, total: 10}
truth:
  generate: {seed: 1000001}
seed: 1
clock: {mode: lockstep}
dds: {domain: 100, transport: localhost}
sensor: {range: [0, 1]}
model: {backend: gmrf, refit_growth: 0.1}
