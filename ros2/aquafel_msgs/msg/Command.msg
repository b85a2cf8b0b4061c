# aquafel/command (idl/mission.idl Command): a lock-step command of the server.
int64 tick
uint32 kind      # IDL enum CommandKind (4 bytes on the wire)
uint32 COMMAND_MOVE=0
uint32 COMMAND_SAMPLE=1
uint32 COMMAND_SWITCH=2
uint32 COMMAND_FINISH=3
uint32 COMMAND_SHUTDOWN=4
int32[] sample_vehicles
int64 count
int32 attempt
int32[] lost_vehicles
int32[] lost_nodes
int32[] server_zones
int32[] awaited_vehicles
int32[] awaited_nodes
