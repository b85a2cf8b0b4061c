// GIS output and the one lon/lat projection (PROJ through GDAL): the files are opened with GDAL's
// own API, as QGIS would, and their corners checked against the lake's GeoJSON outline.
#include "aquafel/io/gis.hpp"

#include <gdal_priv.h>
#include <ogrsf_frmts.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "aquafel/core/zones.hpp"
#include "aquafel/io/geo.hpp"
#include "aquafel/io/geojson.hpp"

namespace {
using namespace aquafel;

const std::string kOutline = std::string(AQUAFEL_SOURCE_DIR) + "/scenarios/maps/ypacarai.geojson";

std::string temp_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("aquafel-gis-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d.string();
}

/// The outline's lon/lat bounding box, read with OGR.
OGREnvelope outline_extent() {
  GDALAllRegister();
  GDALDataset* ds = static_cast<GDALDataset*>(GDALOpenEx(kOutline.c_str(), GDAL_OF_VECTOR, nullptr, nullptr, nullptr));
  EXPECT_NE(ds, nullptr);
  OGREnvelope e;
  if (ds) {
    EXPECT_EQ(ds->GetLayer(0)->GetExtent(&e), OGRERR_NONE);
  }
  GDALClose(ds);
  return e;
}

TEST(Projection, IsTheLocalEquirectangularOfTheMap) {
  const auto p = io::local_projection(-57.35, -25.30);
  const Vec2 centre = p->to_metres(-57.35, -25.30);
  EXPECT_NEAR(centre.x, 0.0, 1e-6);
  EXPECT_NEAR(centre.y, 0.0, 1e-6);
  // x = R (lon - lon0) cos(lat0), y = R (lat - lat0), the closed form the loader documents.
  const double rad = M_PI / 180.0;
  const Vec2 m = p->to_metres(-57.30, -25.25);
  EXPECT_NEAR(m.x, io::kEarthRadiusM * 0.05 * rad * std::cos(-25.30 * rad), 1e-6);
  EXPECT_NEAR(m.y, io::kEarthRadiusM * 0.05 * rad, 1e-6);
  double lon = 0, lat = 0;
  p->to_lonlat(m, &lon, &lat);
  EXPECT_NEAR(lon, -57.30, 1e-12);
  EXPECT_NEAR(lat, -25.25, 1e-12);
}

TEST(Projection, MapCellsAndLonLatRoundTrip) {
  LakeMap map(10, 10, std::vector<std::uint8_t>(100, 1), 100.0, "geo");
  Vec2 c;
  EXPECT_FALSE(map.cells_from_lonlat(-57.3, -25.3, &c));  // no georeference yet
  map.set_georeference(io::georeference(-57.35, -25.30, -500.0, 500.0));
  ASSERT_TRUE(map.cells_from_lonlat(-57.35, -25.30, &c));  // the projection centre
  EXPECT_NEAR(c.x, 5.0, 1e-9);                               // 500 m east of the west edge
  EXPECT_NEAR(c.y, 5.0, 1e-9);                               // 500 m south of the north edge
  double lon = 0, lat = 0;
  ASSERT_TRUE(map.lonlat_from_cells({2.5, 7.25}, &lon, &lat));
  ASSERT_TRUE(map.cells_from_lonlat(lon, lat, &c));
  EXPECT_NEAR(c.x, 2.5, 1e-9);
  EXPECT_NEAR(c.y, 7.25, 1e-9);
  EXPECT_LT(lat, -25.30);  // larger y = further south
}

TEST(GeoTiff, CornersEncloseTheOutlineByTheMapMargin) {
  const LakeMap map = io::load_lake_geojson(kOutline, 100.0);
  std::vector<double> values(map.num_water());
  for (int i = 0; i < map.num_water(); ++i) values[i] = 0.001 * i;
  const std::string dir = temp_dir("tif");
  io::write_geotiff(dir + "/mean.tif", map, values, "mean");

  GDALAllRegister();
  GDALDataset* ds = static_cast<GDALDataset*>(GDALOpen((dir + "/mean.tif").c_str(), GA_ReadOnly));
  ASSERT_NE(ds, nullptr);
  EXPECT_EQ(ds->GetRasterXSize(), map.width());
  EXPECT_EQ(ds->GetRasterYSize(), map.height());
  GDALRasterBand* band = ds->GetRasterBand(1);
  EXPECT_EQ(band->GetRasterDataType(), GDT_Float32);
  int has_nodata = 0;
  EXPECT_EQ(band->GetNoDataValue(&has_nodata), io::kGisNoData);
  EXPECT_TRUE(has_nodata);
  // A water cell holds its value, a land cell (the top-left corner) the nodata value.
  const Cell w = map.water_cells()[10];
  float px = 0;
  ASSERT_EQ(band->RasterIO(GF_Read, w.x, w.y, 1, 1, &px, 1, 1, GDT_Float32, 0, 0), CE_None);
  EXPECT_FLOAT_EQ(px, 0.010f);
  ASSERT_EQ(band->RasterIO(GF_Read, 0, 0, 1, 1, &px, 1, 1, GDT_Float32, 0, 0), CE_None);
  EXPECT_EQ(px, io::kGisNoData);

  // The corners, through the file's own CRS, to WGS84 lon/lat.
  double gt[6];
  ASSERT_EQ(ds->GetGeoTransform(gt), CE_None);
  EXPECT_DOUBLE_EQ(gt[1], 100.0);
  EXPECT_DOUBLE_EQ(gt[5], -100.0);
  const OGRSpatialReference* crs = ds->GetSpatialRef();
  ASSERT_NE(crs, nullptr);
  EXPECT_TRUE(crs->IsProjected());
  OGRSpatialReference wgs84;
  wgs84.SetWellKnownGeogCS("WGS84");
  wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  OGRCoordinateTransformation* ct = OGRCreateCoordinateTransformation(crs, &wgs84);
  ASSERT_NE(ct, nullptr);
  double x[2] = {gt[0], gt[0] + gt[1] * map.width()}, y[2] = {gt[3], gt[3] + gt[5] * map.height()};
  ASSERT_TRUE(ct->Transform(2, x, y));
  OGRCoordinateTransformation::DestroyCT(ct);
  GDALClose(ds);

  const OGREnvelope e = outline_extent();
  const double lat0 = 0.5 * (e.MinY + e.MaxY);
  const double m_per_deg_lat = io::kEarthRadiusM * M_PI / 180.0, m_per_deg_lon = m_per_deg_lat * std::cos(lat0 * M_PI / 180.0);
  const double margin = 200.0;  // RasterSpec::margin_m of load_lake_geojson
  // Top-left: the outline's west and north edges pushed out by the margin (to a few cm).
  EXPECT_NEAR((e.MinX - x[0]) * m_per_deg_lon, margin, 0.05);
  EXPECT_NEAR((y[0] - e.MaxY) * m_per_deg_lat, margin, 0.05);
  // Bottom-right: beyond the east and south edges by the margin, plus less than a cell (rounding).
  EXPECT_GE((x[1] - e.MaxX) * m_per_deg_lon, margin - 0.05);
  EXPECT_LT((x[1] - e.MaxX) * m_per_deg_lon, margin + 100.0);
  EXPECT_GE((e.MinY - y[1]) * m_per_deg_lat, margin - 0.05);
  EXPECT_LT((e.MinY - y[1]) * m_per_deg_lat, margin + 100.0);
  std::filesystem::remove_all(dir);
}

TEST(GeoJson, ZonesAndTracksLieOnTheLakeInLonLat) {
  const LakeMap map = io::load_lake_geojson(kOutline, 100.0);
  std::vector<double> field(map.num_water());
  for (int i = 0; i < map.num_water(); ++i) field[i] = std::sin(0.01 * i) + 1.0;
  ZonePlan plan;
  plan.zones = compute_action_zones(map, field, 3, 20.0, 0.33);
  plan.assignment = {0, 1, 2, 0};
  const Vec2 start = centre_of(map.water_cells()[100]), end = centre_of(map.water_cells()[900]);
  Sample s;
  s.vehicle = 0;
  s.seq = 7;
  s.position = start;
  s.value = 0.42;
  const std::string dir = temp_dir("json");
  io::write_zones_geojson(dir + "/zones.geojson", map, plan);
  io::write_tracks_geojson(dir + "/tracks.geojson", map, {{start, end}}, {s});

  const OGREnvelope lake = outline_extent();
  const double tol = 100.0 / 111e3;  // a cell, in degrees
  GDALDataset* zones = static_cast<GDALDataset*>(GDALOpenEx((dir + "/zones.geojson").c_str(), GDAL_OF_VECTOR, nullptr, nullptr, nullptr));
  ASSERT_NE(zones, nullptr);
  OGRLayer* zl = zones->GetLayer(0);
  EXPECT_EQ(zl->GetFeatureCount(), plan.zones.size());
  OGREnvelope ze;
  ASSERT_EQ(zl->GetExtent(&ze), OGRERR_NONE);
  EXPECT_GE(ze.MinX, lake.MinX - tol);
  EXPECT_LE(ze.MaxX, lake.MaxX + tol);
  EXPECT_GE(ze.MinY, lake.MinY - tol);
  EXPECT_LE(ze.MaxY, lake.MaxY + tol);
  zl->ResetReading();
  OGRFeature* f = zl->GetNextFeature();
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->GetFieldAsInteger("zone"), 0);
  EXPECT_DOUBLE_EQ(f->GetFieldAsDouble("priority"), plan.zones.priority[0]);
  int n = 0;
  const int* vehicles = f->GetFieldAsIntegerList("vehicles", &n);
  ASSERT_EQ(n, 2);
  EXPECT_EQ(vehicles[0], 0);
  EXPECT_EQ(vehicles[1], 3);
  OGRFeature::DestroyFeature(f);
  GDALClose(zones);

  GDALDataset* tracks = static_cast<GDALDataset*>(GDALOpenEx((dir + "/tracks.geojson").c_str(), GDAL_OF_VECTOR, nullptr, nullptr, nullptr));
  ASSERT_NE(tracks, nullptr);
  OGRLayer* tl = tracks->GetLayer(0);
  EXPECT_EQ(tl->GetFeatureCount(), 2);  // one track, one sample
  tl->ResetReading();
  OGRFeature* track = tl->GetNextFeature();
  OGRFeature* sample = tl->GetNextFeature();
  ASSERT_TRUE(track && sample);
  EXPECT_STREQ(track->GetFieldAsString("kind"), "track");
  EXPECT_NEAR(track->GetFieldAsDouble("distance_km"), distance(start, end) * 0.1, 1e-9);
  EXPECT_DOUBLE_EQ(sample->GetFieldAsDouble("value"), 0.42);
  const OGRPoint* p = sample->GetGeometryRef()->toPoint();
  Vec2 back;
  ASSERT_TRUE(map.cells_from_lonlat(p->getX(), p->getY(), &back));
  EXPECT_NEAR(back.x, start.x, 1e-3);  // RFC 7946: 7 decimals of a degree
  EXPECT_NEAR(back.y, start.y, 1e-3);
  OGRFeature::DestroyFeature(track);
  OGRFeature::DestroyFeature(sample);
  GDALClose(tracks);
  std::filesystem::remove_all(dir);
}

}  // namespace
