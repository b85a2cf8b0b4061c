# Issue 8 B.5: the server SIGKILLed at half the mission, about when it switches to exploitation, and restarted 3 s
# later. 2 of about 20 runs once gave lake MSE 0.0049 (3 zones, a true peak without a zone): the restarted server had
# made the switch before the fleet resent the samples in its outboxes. The switch now waits for them (c2a0daf).
name: realtime-server-restart-at-switch
map: ../maps/ypacarai.geojson
cell_size_m: 100
vehicles: 4
planner: aquafel_federated
profile: reference
distances_km: {exploration: 10, total: 20}
truth:
  generate: {seed: 1000001}
seed: 1
clock: {mode: realtime, time_scale: 400, speed_mps: 2.0, guidance_timeout_s: 120}
dds: {domain: 72, transport: localhost}
faults:
  - {at: 0.5, kill: server, restart_after_s: 3}
