# aquafel/mission (idl/mission.idl Mission): the mission the server runs.
string scenario
string digest
string map_name
int32 width      # cells
int32 height     # cells
int32 vehicles
string planner
string profile
uint32 phase     # IDL enum Phase (4 bytes on the wire)
uint32 PHASE_EXPLORATION=0
uint32 PHASE_EXPLOITATION=1
uint32 PHASE_DONE=2
uint64 seed
bool lockstep
int64 tick
