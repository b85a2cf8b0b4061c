# One vehicle in real time for the onboard tests (failsafe, sensor replay, gpsd): enhanced GP-PSO
# (exploration), 1.5 km at 2 m/s, time scale 100 (7.5 s of wall time when moving).
name: onboard-1asv
map: ../../../scenarios/maps/ypacarai.geojson
cell_size_m: 100
vehicles: 1
planner: egpso_explore
profile: reference
distances_km: {total: 1.5}
truth:
  generate: {seed: 1000001}
seed: 1
clock: {mode: realtime, time_scale: 100, speed_mps: 2.0, guidance_timeout_s: 20}
dds: {domain: 180, transport: localhost}
