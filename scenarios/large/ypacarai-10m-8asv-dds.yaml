# Issue 11: the distributed lock-step run of the 616,000-cell case (ypacarai-10m-32asv.yaml with
# 8 ASVs and 5 + 5 km per vehicle): the server and 8 vehicle processes over DDS on loopback,
# domain 102. (With 32 secured vehicle processes the start-up had not completed after 6 minutes
# on the shared 2-core machine, load average 70-114; docs/benchmarks.md.)
#   aquafel-run scenarios/large/ypacarai-10m-8asv-dds.yaml --out DIR --timeout 3600
name: ypacarai-10m-8asv-dds
map: ../maps/ypacarai.geojson
cell_size_m: 10
planner: aquafel_centralized
distances_km: {exploration: 5, total: 10}
vehicles: 8
profile: improved
truth:
  generate: {seed: 1000001, scale: 10}   # the paper's peaks, sized in metres as at 100 m cells
seed: 1
clock: {mode: lockstep}
dds: {domain: 102, transport: localhost}
sensor: {range: [0, 1]}
# The paper's kinematics and length-scales in metres: 10x in cells.
mission: {vmax: 30, length_scale: 100, length_scale_bounds: [1, 100]}
# GMRF: alpha 3 (Matern nu = 2), ranges up to 400 cells (4 km), a lattice of at most 6,000
# nodes (spacing 11 cells here: a fit must stay within the 4 s liveness lease), ML-II refit after every 25 % more samples (and >= 4 more).
model: {backend: gmrf, alpha: 3, extension: 0, edge: neumann, range_max: 400, max_nodes: 6000, refit_growth: 0.25}
starts: [[80, 560], [370, 160], [780, 810], [740, 1240], [200, 400], [320, 920], [640, 600], [520, 100]]
