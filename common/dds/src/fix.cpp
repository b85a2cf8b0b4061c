#include "aquafel/dds/fix.hpp"

#include <cmath>
#include <limits>

namespace aquafel::dds {
namespace {
// sensor_msgs/NavSatStatus and NavSatFix constants (idl/navsatfix.idl).
namespace status = sensor_msgs::msg::NavSatStatus_Constants;
namespace covariance = sensor_msgs::msg::NavSatFix_Constants;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
}  // namespace

std::string fix_frame_id(int vehicle) { return "aquafel/vehicle_" + std::to_string(vehicle); }

GeoFix fix_of(const LakeMap& map, Vec2 cells, double unix_s, int vehicle) {
  GeoFix f;
  f.unix_s = unix_s;
  f.frame_id = fix_frame_id(vehicle);
  f.valid = map.lonlat_from_cells(cells, &f.lon_deg, &f.lat_deg);
  if (!f.valid) f.lat_deg = f.lon_deg = kNan;
  return f;
}

sensor_msgs::msg::NavSatFix to_idl(const GeoFix& f) {
  sensor_msgs::msg::NavSatFix m;
  const double sec = std::floor(f.unix_s);
  auto nanosec = static_cast<std::int64_t>(std::llround((f.unix_s - sec) * 1e9));
  std::int64_t whole = static_cast<std::int64_t>(sec);
  if (nanosec >= 1000000000) {  // rounding up to the next second
    nanosec -= 1000000000;
    ++whole;
  }
  m.header().stamp().sec(static_cast<std::int32_t>(whole));
  m.header().stamp().nanosec(static_cast<std::uint32_t>(nanosec));
  m.header().frame_id(f.frame_id);
  m.status().status(f.valid ? status::STATUS_FIX : status::STATUS_NO_FIX);
  m.status().service(0);
  m.latitude(f.valid ? f.lat_deg : kNan);
  m.longitude(f.valid ? f.lon_deg : kNan);
  m.altitude(kNan);
  m.position_covariance().fill(0.0);
  m.position_covariance_type(covariance::COVARIANCE_TYPE_UNKNOWN);
  return m;
}

GeoFix from_idl(const sensor_msgs::msg::NavSatFix& m) {
  GeoFix f;
  f.valid = m.status().status() >= status::STATUS_FIX;
  f.lat_deg = m.latitude();
  f.lon_deg = m.longitude();
  f.unix_s = m.header().stamp().sec() + m.header().stamp().nanosec() * 1e-9;
  f.frame_id = m.header().frame_id();
  return f;
}

}  // namespace aquafel::dds
