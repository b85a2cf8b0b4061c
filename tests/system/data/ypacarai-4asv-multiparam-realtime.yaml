# Several water parameters in real time with a zone node lost (system test): the three-parameter
# mission of scenarios/ypacarai-4asv-multiparam.yaml at 400x, node/1 SIGKILLed at 60 % of the
# mission: the server takes its zone over, learning every parameter from the zone's resent samples.
name: ypacarai-4asv-multiparam-realtime
map: ../../../scenarios/maps/ypacarai.geojson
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
clock: {mode: realtime, time_scale: 400, speed_mps: 2.0, guidance_timeout_s: 120}
dds: {domain: 179, transport: localhost}
sensor: {range: [0, 1]}
faults:
  - {at: 0.6, kill: node/1}
