#pragma once
/// The project's one lon/lat <-> metres projection, through PROJ (GDAL's OGR API): the local
/// equirectangular projection of a lake map about the centre (lon0, lat0) of its outline's
/// bounding box, on the sphere of the mean Earth radius (see geojson.hpp for its error):
///   +proj=eqc +lat_ts=LAT0 +lat_0=LAT0 +lon_0=LON0 +x_0=0 +y_0=0 +R=6371008.8 +units=m
/// This is also the CRS of the GeoTIFF maps (gis.hpp); WGS84 lon/lat are taken as spherical
/// coordinates on that sphere (no datum shift: the difference is far below a 100 m cell).
#include <memory>
#include <string>

#include "aquafel/core/map.hpp"

namespace aquafel::io {

/// Mean Earth radius (IUGG) of the projection's sphere.
constexpr double kEarthRadiusM = 6371008.8;

/// The PROJ string of the local projection about (lon0, lat0).
std::string local_crs_proj(double lon0_deg, double lat0_deg);
/// Its WKT (for GeoTIFF and GIS files).
std::string local_crs_wkt(double lon0_deg, double lat0_deg);

/// The local projection about (lon0, lat0) as the core's GeoProjection. Thread-safe.
std::shared_ptr<const GeoProjection> local_projection(double lon0_deg, double lat0_deg);

/// A map's georeference about (lon0, lat0) with its top-left corner at (west_m, north_m), with
/// the projection attached.
GeoReference georeference(double lon0_deg, double lat0_deg, double west_m, double north_m);

}  // namespace aquafel::io
