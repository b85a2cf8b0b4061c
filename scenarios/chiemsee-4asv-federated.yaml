# AquaFeL-PSO with federated learning, 4 ASVs, on the project's own outline of the Chiemsee
# (Bavaria): a lake with three islands (maps/README.md); 10 km exploration + 10 km exploitation per
# vehicle; lock-step clock. Vehicles go round the islands (mission.keep_off_land, every profile).
name: chiemsee-4asv-federated
map: maps/chiemsee.geojson
cell_size_m: 100
vehicles: 4
planner: aquafel_federated
profile: improved
distances_km: {exploration: 10, total: 20}
truth:
  generate: {seed: 1000001}
seed: 1
clock: {mode: lockstep}
dds: {domain: 221, transport: localhost}
sensor: {range: [0, 1]}       # the simulated sensor reads the truth, normalised to [0, 1]
