# aquafel/zone_plan (idl/zones.idl ZonePlan): the action zones at the phase switch.
int64 tick
float64 radius                   # cells
int32[] centre                   # water index of each zone's centre
float64[] peak
float64[] priority
int32[] assignment               # zone of each vehicle
float64 global_max_uncertainty_x
float64 global_max_uncertainty_y
