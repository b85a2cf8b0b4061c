# Issue 8: the server SIGKILLed at half the mission, about when it switches to exploitation, and restarted 3 s later.
# Before ed075cc, 2 of about 20 runs (two CI runs) gave lake MSE 0.0049 instead of 0.0005-0.0012: in both the restarted
# server made the switch (3 zones, one true peak without a zone, peak error 0.118). ed075cc journals what a restarted
# server lacked (the fleet best at once, the switch with its states); after it, 16 of 16 runs gave 0.00043-0.00077
# (11 with the switch made by the restarted server). Kept out of CI until more runs confirm it.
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
