# Issue 11: a synthetic lake of about 1.29 million water cells (maps/lago-grande.geojson, made by
# tools/make_large_lake.py) at 10 m cells, 32 ASVs, AquaFeL centralized, 72 + 72 km per vehicle,
# the GMRF backend.
#   aquafel-run scenarios/large/lago-grande-10m-32asv.yaml --in-process --out DIR --timeout 7200
name: lago-grande-10m-32asv
map: ../maps/lago-grande.geojson
cell_size_m: 10
planner: aquafel_centralized
distances_km: {exploration: 72, total: 144}
vehicles: 32
profile: improved
truth:
  generate: {seed: 1000001, scale: 10}   # the paper's peaks, sized in metres as at 100 m cells
seed: 1
clock: {mode: lockstep}
dds: {domain: 101, transport: localhost}
sensor: {range: [0, 1]}
# The paper's kinematics and length-scales in metres: 10x in cells.
mission: {vmax: 30, length_scale: 100, length_scale_bounds: [1, 100]}
# GMRF: alpha 3 (Matern nu = 2), ranges up to 400 cells (4 km), a lattice of at most 25,000
# nodes (spacing 8 cells here), ML-II refit after every 25 % more samples (and >= 4 more).
model: {backend: gmrf, alpha: 3, extension: 0, edge: neumann, range_max: 400, max_nodes: 25000, refit_growth: 0.25}
starts: [[500, 800], [640, 800], [780, 800], [920, 800], [1060, 800], [1200, 800], [1340, 800], [1480, 800], [500, 1050], [640, 1050], [780, 1050], [920, 1050], [1060, 1050], [1200, 1050], [1340, 1050], [1480, 1050], [500, 1300], [640, 1300], [780, 1300], [920, 1300], [1060, 1300], [1200, 1300], [1340, 1300], [1480, 1300], [500, 1550], [640, 1550], [780, 1550], [920, 1550], [1060, 1550], [1200, 1550], [1340, 1550], [1480, 1550]]
