# The default scenario with another zone-model encoding than the default p8-delta+deflate (issue
# 10 goal 4): plain q8. The zone nodes apply the loss in the core, so the distributed run equals
# the in-process one bit for bit.
name: ypacarai-4asv-federated-q8
map: ../../../scenarios/maps/ypacarai.geojson
cell_size_m: 100
vehicles: 4
planner: aquafel_federated
profile: reference
distances_km: {exploration: 10, total: 20}
truth:
  generate: {seed: 1000001}
seed: 1
clock: {mode: lockstep}
dds: {domain: 11, transport: localhost}
sensor: {range: [0, 1]}
mission: {model_encoding: q8}
