# Several water parameters at once (issue 12): the default federated mission, profile improved,
# with a multiparameter probe that reads turbidity, chlorophyll-a and ammonium in every
# sample. Each parameter has its own ground truth (the paper's generator, its own seed; fields
# normalised to [0, 1]). The server and every zone node learn one GP per parameter; the swarm
# steers by their contamination index (a weighted sum of each parameter normalised by its range;
# `worse: low` for one whose low values are the pollution, such as oxygen; docs/architecture.md);
# zone models carry one grid per parameter. report.json has `per_parameter`, figures/ and
# maps/ one set per parameter. A probe's named fields (`field:`) are read from
# udp:/serial:/replay: lines such as
# "12.0,Turb=0.41,Chl=0.22,NH4=0.08" (vehicle/README.md).
#   aquafel-run scenarios/ypacarai-4asv-multiparam.yaml --out DIR
name: ypacarai-4asv-multiparam
map: maps/ypacarai.geojson
cell_size_m: 100
vehicles: 4
planner: aquafel_federated
profile: improved
distances_km: {exploration: 10, total: 20}
parameters:
  - {name: turbidity, field: Turb, truth: {generate: {seed: 1000001}}}
  - {name: chlorophyll, field: Chl, truth: {generate: {seed: 2000003}}}
  - {name: ammonium, field: NH4, truth: {generate: {seed: 3000005}}}
seed: 1
clock: {mode: lockstep, speed_mps: 2}
dds: {domain: 45, transport: localhost}
sensor: {range: [0, 1]}
