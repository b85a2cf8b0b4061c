# Issue 11: the project's Ypacarai outline at 10 m cells (about 616,000 water cells), 32 ASVs,
# AquaFeL centralized, 70 + 70 km per vehicle (about 11,000 samples: one sample per vehicle per iteration), the GMRF backend.
#   aquafel-run scenarios/large/ypacarai-10m-32asv.yaml --in-process --out DIR --timeout 7200
name: ypacarai-10m-32asv
map: ../maps/ypacarai.geojson
cell_size_m: 10
planner: aquafel_centralized
distances_km: {exploration: 70, total: 140}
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
# nodes (spacing 5 cells here), ML-II refit after every 25 % more samples (and >= 4 more).
model: {backend: gmrf, alpha: 3, extension: 0, edge: neumann, range_max: 400, max_nodes: 25000, refit_growth: 0.25}
starts: [[80, 560], [370, 160], [780, 810], [740, 1240], [200, 400], [320, 920], [640, 600], [520, 100], [910, 1130], [490, 510], [110, 590], [400, 190], [810, 840], [770, 1270], [230, 430], [350, 950], [670, 630], [550, 130], [940, 1160], [520, 540], [140, 620], [430, 220], [840, 870], [800, 1300], [260, 460], [380, 980], [700, 660], [580, 160], [970, 1190], [550, 570], [170, 650], [460, 250]]
