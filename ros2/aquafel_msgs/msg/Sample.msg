# aquafel/sample (idl/vehicle.idl Sample): one water-quality sample. Positions in cells
# (x east, y south); (vehicle, boot, seq) identifies it across restarts.
int32 vehicle
uint32 boot
uint64 seq
int64 tick
float64 x
float64 y
float64 value
float64 clock    # when: the mission clock (cells a boat at the mission's speed travels by then)
int32 learner    # who fits it: -1 the server, k zone node k
uint8[<=4096] payload    # further sensor data (scenario sensor.payload_bytes); empty by default
float64[<=7] more    # several water parameters: the values of parameters 1..K-1
