#pragma once
/// GIS output of a run (GDAL): the final map as GeoTIFF rasters and the action zones and the
/// vehicles' tracks as GeoJSON, for QGIS and friends.
///
/// CRS: a map with a georeference (a lon/lat GeoJSON outline) gives GeoTIFFs in the map's local
/// projection (aquafel/io/geo.hpp: PROJ eqc about the lake's centre on the sphere R = 6371008.8 m,
/// written into the file as WKT), pixel = map cell, top-left corner = the grid's; the GeoJSON files
/// are RFC 7946 (WGS84 lon/lat, reprojected by GDAL). A map without a georeference (an occupancy
/// CSV) gives files without a CRS in local metres: x = column * cell, y = -row * cell.
#include <string>
#include <vector>

#include "aquafel/core/map.hpp"
#include "aquafel/core/messages.hpp"

namespace aquafel::io {

/// The value of the GeoTIFFs' pixels outside the water.
constexpr float kGisNoData = -9999.0f;

/// Writes `values` (one per water cell, water-index order) as a one-band float32 GeoTIFF of the
/// map's grid, `kGisNoData` outside the water, band description `name`. Throws
/// std::runtime_error naming the file when GDAL cannot write it or the sizes do not match.
void write_geotiff(const std::string& path, const LakeMap& map, const std::vector<double>& values,
                   const std::string& name);

/// The action zones as GeoJSON: one MultiPolygon feature per zone, the outline of its cells, with
/// properties zone, priority, peak (the field at its centre), centre_x / centre_y (cells),
/// radius_m, cells and vehicles (the ids assigned to it).
void write_zones_geojson(const std::string& path, const LakeMap& map, const ZonePlan& plan);

/// The trajectories as GeoJSON: one LineString per vehicle (properties vehicle, kind "track",
/// distance_km) and one Point per sample (properties vehicle, kind "sample", seq, value).
void write_tracks_geojson(const std::string& path, const LakeMap& map,
                          const std::vector<std::vector<Vec2>>& tracks, const std::vector<Sample>& samples);

}  // namespace aquafel::io
