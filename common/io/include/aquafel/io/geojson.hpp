#pragma once
/// Lake outlines from GeoJSON (RFC 7946).
///
/// Accepted input: a FeatureCollection whose
///  - Polygon and MultiPolygon features are the lake (every polygon is water, holes are islands);
///  - Point features with a string "name" property are named points (inlets, towns); Points
///    without a name and features with a null geometry are ignored;
///  - any other geometry type (LineString, GeometryCollection, ...) is an error.
/// Positions are [lon, lat] WGS84 degrees (an altitude, if present, is ignored), projected to local
/// metres (x east, y north) with an equirectangular projection about the centre (lon0, lat0) of
/// the lake polygons' bounding box (PROJ's eqc, aquafel/io/geo.hpp):
///   x = R * (lon - lon0) * cos(lat0),  y = R * (lat - lat0)   (angles in radians, R = 6371008.8 m).
/// Error of that projection: the east-west scale is exact only at lat0 and drifts by
/// tan(lat0) * dlat; for Ypacarai (lat0 ~ -25.3 deg, +-7.5 km north-south, +-5 km east-west) a
/// shore point moves by at most ~3 m. The spherical mean radius itself differs from the WGS84
/// ellipsoid's local radii by ~0.2 % (east-west) and ~0.4 % (north-south) at that latitude, i.e.
/// <= ~60 m across 15 km and ~0.5 % of the area: below one 100 m cell, so negligible for the grid.
/// Not handled: outlines crossing the antimeridian or reaching the poles.
///
/// A top-level foreign member "aquafel:units": "metres" (or "meters") means positions are already
/// local metres (x east, y north) and are used as they are; "degrees" is the default.
/// A top-level "name" string names the lake; otherwise the file's stem does.
/// Outer rings spanning more than kMaxLakeExtentM (200 km) are an error naming the vertex
/// farthest from the others.
#include <string>
#include <vector>

#include "aquafel/core/map.hpp"
#include "aquafel/core/polygon.hpp"
#include "aquafel/core/types.hpp"

namespace aquafel::io {

/// Largest east-west or north-south extent of the lake polygons' outer rings: a larger outline
/// is refused (almost always a vertex typed wrong, e.g. a latitude of 0); crop larger lakes.
constexpr double kMaxLakeExtentM = 200e3;

struct LakeOutline {
  std::vector<Polygon> polygons;      ///< local metres, x east, y north; rings stored open
  std::vector<NamedPoint> points_m;   ///< same frame as the polygons
  std::string name;                   ///< top-level "name" member, else the file stem
  bool projected_from_lonlat = false; ///< true when the input was lon/lat degrees
  double lon0_deg = 0.0;              ///< projection centre (meaningful when projected)
  double lat0_deg = 0.0;
};

/// Parses GeoJSON text. `source` names the input in error messages and gives the default name
/// (its stem: "maps/foo.geojson" -> "foo"). Throws std::runtime_error "<source>: <problem>".
LakeOutline parse_lake_geojson(const std::string& text, const std::string& source = "<string>");

/// Reads and parses a GeoJSON file. Throws std::runtime_error naming the file and the problem.
LakeOutline read_lake_geojson(const std::string& path);

/// Reads a GeoJSON file and rasterises it (see aquafel::rasterise_lake). Errors from the
/// rasteriser are rethrown as std::runtime_error prefixed with the path.
LakeMap load_lake_geojson(const std::string& path, const RasterSpec& spec);
LakeMap load_lake_geojson(const std::string& path, double cell_size_m);

}  // namespace aquafel::io
