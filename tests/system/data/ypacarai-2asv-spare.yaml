# Spare vehicles (system test): 2 ASVs, improved, with spare_vehicles_explore; on this truth the
# exploration finds one action zone, so one vehicle exploits it and the other goes on exploring
# under the server's guidance (plan assignment [0, -1]); distributed equals in-process.
name: ypacarai-2asv-spare
map: ../../../scenarios/maps/ypacarai.geojson
cell_size_m: 100
vehicles: 2
planner: aquafel_federated
profile: improved
distances_km: {exploration: 10, total: 20}
truth:
  generate: {seed: 1000007}
seed: 1
clock: {mode: lockstep}
dds: {domain: 189, transport: localhost}
sensor: {range: [0, 1]}
mission: {spare_vehicles_explore: true}
