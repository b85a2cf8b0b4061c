# aquafel vehicle agent configuration (read by aquafel-vehicle.service).
# The mission the boat joins: the same scenario file the server runs (map, fleet, planner, profile,
# DDS domain and transport). Edit the DDS section for the boat's radio network, e.g.
#   dds: {domain: 11, transport: udp}  and set in /etc/default/aquafel-vehicle:
#   AQUAFEL_VEHICLE_OPTS="--interfaces 10.0.0.12 --peers 10.0.0.1"
name: ypacarai-4asv-federated
map: /usr/share/aquafel/scenarios/maps/ypacarai.geojson
cell_size_m: 100
vehicles: 4
planner: aquafel_federated
profile: reference
distances_km: {exploration: 10, total: 20}
truth:
  generate: {seed: 1000001}
seed: 1
clock: {mode: realtime, time_scale: 1, speed_mps: 2.0, guidance_timeout_s: 30}
dds: {domain: 11, transport: localhost}
