#pragma once
/// Onboard interfaces of the vehicle agent: where the boat is (position source), what the water
/// sensor reads (sensor source), and where it is told to go (waypoint output). Simulated by
/// default; real ones for deployment. Specs are strings from the command line:
///   --position simulated | gpsd[:HOST[:PORT]]
///   --sensor   simulated | replay:FILE.csv | udp:PORT | serial:DEVICE
///   --waypoints none | dds | udp:HOST:PORT | serial:DEVICE   (dds: topic "aquafel/waypoint")
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "aquafel/core/map.hpp"
#include "aquafel/core/truth.hpp"
#include "aquafel/core/vehicle_agent.hpp"

namespace aquafel::vehicle {

/// Mission time in seconds, shared by the sources that need it (replay).
struct MissionClock {
  double now = 0.0;
};

/// The boat's position in cells, when a fix is available (nullopt: no new fix).
class PositionSource {
 public:
  virtual ~PositionSource() = default;
  virtual std::optional<Vec2> poll() = 0;
  virtual std::string describe() const = 0;
};

/// Where the agent wants to go next. Lines "$AQWPT,<seq>,<lat>,<lon>,<x_cells>,<y_cells>\r\n"
/// (lat/lon empty when the map has no georeference); "$AQHLD,<seq>,..." while holding position.
class WaypointOutput {
 public:
  virtual ~WaypointOutput() = default;
  virtual void send(Vec2 cells, bool hold) = 0;
};

/// nullptr for "simulated" (the agent's own kinematics).
std::unique_ptr<PositionSource> make_position_source(const std::string& spec, const LakeMap& map);
/// Simulated reads the scenario's ground truths (one per water parameter); replay reads a
/// recorded log "time_s,value" by mission time; udp / serial read the latest "value" (or
/// "...,value") line of an instrument. With several parameters, `fields` names each one's field
/// (case-insensitive) in multi-value lines of named values, as a multiparameter probe sends them
/// (AML style: "time_s,Cond=0.512,Temp=23.4,pH=7.81"; replay: time first, then the fields).
std::unique_ptr<Sensor> make_sensor(const std::string& spec, const std::vector<const GroundTruth*>& truths,
                                    const MissionClock& clock, std::vector<std::string> fields = {});
/// The named numeric fields of a line ("name=value" or "name: value", comma-separated; names in
/// lower case, units after a number ignored).
std::map<std::string, double> named_values(const std::string& line);
/// nullptr for "none".
std::unique_ptr<WaypointOutput> make_waypoint_output(const std::string& spec, const LakeMap& map);

}  // namespace aquafel::vehicle
