#pragma once
/// A vehicle's position as ROS 2's sensor_msgs/NavSatFix (idl/navsatfix.idl), published on
/// "aquafel/vehicle_N/fix" ("rt/aquafel/vehicle_N/fix" with ROS 2 names) when the scenario says
/// dds: {navsatfix: true}. Pure conversions (no Fast DDS entities): unit-tested without sockets.
#include <string>

#include "aquafel/core/map.hpp"
#include "aquafel/core/types.hpp"
#include "aquafel/dds/idl.hpp"

namespace aquafel::dds {

/// A position fix in WGS 84 degrees at a Unix time.
struct GeoFix {
  bool valid = false;  ///< false: the map has no georeference (STATUS_NO_FIX, NaN coordinates)
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double unix_s = 0.0;   ///< header.stamp
  std::string frame_id;  ///< header.frame_id
};

/// The fix of position `cells` on `map` (its georeference, the one lon/lat projection of
/// common/io) at `unix_s`, with frame_id "aquafel/vehicle_N".
GeoFix fix_of(const LakeMap& map, Vec2 cells, double unix_s, int vehicle);

/// NavSatFix of a fix: status STATUS_FIX (STATUS_NO_FIX when not valid), service 0 (the
/// position is the agent's, not a receiver's: no constellation to name), altitude NaN (none),
/// covariance unknown (type 0, zeros). Stamp: seconds and nanoseconds of `unix_s` (floor).
sensor_msgs::msg::NavSatFix to_idl(const GeoFix& f);
/// Back (tests, monitors); valid = status >= STATUS_FIX.
GeoFix from_idl(const sensor_msgs::msg::NavSatFix& m);

/// The frame_id of vehicle N's fixes: "aquafel/vehicle_N".
std::string fix_frame_id(int vehicle);

}  // namespace aquafel::dds
