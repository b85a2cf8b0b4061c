#include "aquafel/io/geojson.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iostream>
#include <stdexcept>
#include <string>

#include "aquafel/core/polygon.hpp"
#include "aquafel/io/formats.hpp"

namespace aquafel::io {
namespace {

const std::string kBundled = std::string(AQUAFEL_SOURCE_DIR) + "/scenarios/maps/ypacarai.geojson";

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no std::runtime_error thrown)";
}

bool contains(const std::string& s, const std::string& what) {
  return s.find(what) != std::string::npos;
}

const char* kMetres = R"({
  "type": "FeatureCollection",
  "name": "Test pond",
  "aquafel:units": "metres",
  "features": [
    {"type": "Feature", "properties": {},
     "geometry": {"type": "Polygon", "coordinates": [
       [[0, 0], [1000, 0], [1000, 1000], [0, 1000], [0, 0]],
       [[400, 400], [400, 600], [600, 600], [600, 400], [400, 400]]]}},
    {"type": "Feature", "properties": {"name": "Inlet"},
     "geometry": {"type": "Point", "coordinates": [250, 750]}},
    {"type": "Feature", "properties": {"depth": 3},
     "geometry": {"type": "Point", "coordinates": [500, 500]}},
    {"type": "Feature", "properties": null, "geometry": null}
  ]
})";

TEST(GeoJson, ParsesInlineMetresFeatureCollection) {
  const LakeOutline o = parse_lake_geojson(kMetres);
  EXPECT_EQ(o.name, "Test pond");
  EXPECT_FALSE(o.projected_from_lonlat);
  ASSERT_EQ(o.polygons.size(), 1u);
  ASSERT_EQ(o.polygons[0].outer.size(), 4u);  // closing position dropped
  ASSERT_EQ(o.polygons[0].holes.size(), 1u);
  EXPECT_EQ(o.polygons[0].outer[2], (Vec2{1000, 1000}));
  EXPECT_DOUBLE_EQ(polygon_area_m2(o.polygons[0]), 1e6 - 4e4);
  ASSERT_EQ(o.points_m.size(), 1u);  // the unnamed point is ignored
  EXPECT_EQ(o.points_m[0].name, "Inlet");
  EXPECT_EQ(o.points_m[0].position, (Vec2{250, 750}));

  RasterSpec spec;
  spec.cell_size_m = 100;
  spec.margin_m = 0;
  const LakeMap m = rasterise_lake(o.polygons, spec, o.name, o.points_m);
  EXPECT_EQ(m.num_water(), 96);
  ASSERT_NE(m.point("Inlet"), nullptr);
  EXPECT_NEAR(m.point("Inlet")->position.x, 2.5, 1e-9);
  EXPECT_NEAR(m.point("Inlet")->position.y, 2.5, 1e-9);  // 750 m north -> row 2 (from the top)
}

TEST(GeoJson, MultiPolygonGivesOnePolygonEach) {
  const LakeOutline o = parse_lake_geojson(R"({"type": "FeatureCollection",
    "aquafel:units": "metres", "features": [
    {"type": "Feature", "properties": {}, "geometry": {"type": "MultiPolygon", "coordinates": [
      [[[0, 0], [100, 0], [100, 100], [0, 0]]],
      [[[500, 500], [600, 500], [600, 600], [500, 600], [500, 500]]]]}}]})");
  ASSERT_EQ(o.polygons.size(), 2u);
  EXPECT_EQ(o.polygons[0].outer.size(), 3u);
  EXPECT_EQ(o.polygons[1].outer.size(), 4u);
}

TEST(GeoJson, NameDefaultsToTheSourceStem) {
  const std::string fc = R"({"type": "FeatureCollection", "aquafel:units": "metres",
    "features": [{"type": "Feature", "properties": {}, "geometry": {"type": "Polygon",
    "coordinates": [[[0, 0], [100, 0], [100, 100], [0, 0]]]}}]})";
  EXPECT_EQ(parse_lake_geojson(fc, "some/dir/pond_a.geojson").name, "pond_a");
  EXPECT_EQ(parse_lake_geojson(fc).name, "lake");
}

TEST(GeoJson, LonLatKilometreSquareProjectsToAboutOneSquareKilometre) {
  // A square of ~1 km side at Ypacarai's latitude: 1 km = 1/111.195 deg of latitude and
  // 1/(111.195 cos 25.3 deg) deg of longitude.
  const double dlat = 1.0 / 111.195;
  const double dlon = dlat / std::cos(25.3 * 3.14159265358979323846 / 180.0);
  const double lon = -57.35, lat = -25.3;
  char buf[1024];
  std::snprintf(buf, sizeof buf, R"({"type": "FeatureCollection", "features": [
    {"type": "Feature", "properties": {}, "geometry": {"type": "Polygon", "coordinates": [[
      [%.7f, %.7f], [%.7f, %.7f], [%.7f, %.7f], [%.7f, %.7f], [%.7f, %.7f]]]}},
    {"type": "Feature", "properties": {"name": "NE"},
     "geometry": {"type": "Point", "coordinates": [%.7f, %.7f]}}]})",
                lon, lat, lon + dlon, lat, lon + dlon, lat + dlat, lon, lat + dlat, lon, lat,
                lon + dlon, lat + dlat);
  const LakeOutline o = parse_lake_geojson(buf);
  EXPECT_TRUE(o.projected_from_lonlat);
  EXPECT_NEAR(o.lon0_deg, lon + dlon / 2, 1e-6);
  EXPECT_NEAR(o.lat0_deg, lat + dlat / 2, 1e-6);
  ASSERT_EQ(o.polygons.size(), 1u);
  EXPECT_NEAR(polygon_area_m2(o.polygons[0]), 1e6, 2e3);  // within 0.2 %
  // Centred on the bounding box, x east and y north.
  ASSERT_EQ(o.points_m.size(), 1u);
  EXPECT_NEAR(o.points_m[0].position.x, 500.0, 1.0);
  EXPECT_NEAR(o.points_m[0].position.y, 500.0, 1.0);
}

TEST(GeoJson, MalformedJsonNamesTheSourceAndTheOffset) {
  const std::string e = error_of([] { parse_lake_geojson("{\"type\": \"Feature", "bad.geojson"); });
  EXPECT_TRUE(contains(e, "bad.geojson")) << e;
  EXPECT_TRUE(contains(e, "invalid JSON at byte")) << e;
  EXPECT_TRUE(contains(e, "line 1")) << e;
}

TEST(GeoJson, MissingFeaturesIsAnError) {
  const std::string e = error_of([] { parse_lake_geojson(R"({"type": "FeatureCollection"})"); });
  EXPECT_TRUE(contains(e, "missing \"features\"")) << e;
}

TEST(GeoJson, OpenRingIsAnErrorNamingTheFeature) {
  const std::string e = error_of([] {
    parse_lake_geojson(R"({"type": "FeatureCollection", "aquafel:units": "metres", "features": [
      {"type": "Feature", "properties": {"name": "X"}, "geometry": {"type": "Point", "coordinates": [1, 1]}},
      {"type": "Feature", "properties": {}, "geometry": {"type": "Polygon",
       "coordinates": [[[0, 0], [100, 0], [100, 100], [0, 100]]]}}]})");
  });
  EXPECT_TRUE(contains(e, "feature 1")) << e;
  EXPECT_TRUE(contains(e, "not closed")) << e;
}

TEST(GeoJson, RingWithTooFewPositionsIsAnError) {
  const std::string e = error_of([] {
    parse_lake_geojson(R"({"type": "FeatureCollection", "aquafel:units": "metres", "features": [
      {"type": "Feature", "properties": {}, "geometry": {"type": "Polygon",
       "coordinates": [[[0, 0], [100, 0], [0, 0]]]}}]})");
  });
  EXPECT_TRUE(contains(e, "feature 0")) << e;
  EXPECT_TRUE(contains(e, "3 positions")) << e;
}

TEST(GeoJson, UnsupportedGeometryIsAnError) {
  const std::string e = error_of([] {
    parse_lake_geojson(R"({"type": "FeatureCollection", "features": [
      {"type": "Feature", "properties": {}, "geometry": {"type": "LineString",
       "coordinates": [[0, 0], [1, 1]]}}]})");
  });
  EXPECT_TRUE(contains(e, "feature 0")) << e;
  EXPECT_TRUE(contains(e, "LineString")) << e;
}

TEST(GeoJson, CoordinateThatIsNotANumberPairIsAnError) {
  const std::string e = error_of([] {
    parse_lake_geojson(R"({"type": "FeatureCollection", "aquafel:units": "metres", "features": [
      {"type": "Feature", "properties": {}, "geometry": {"type": "Polygon",
       "coordinates": [[[0, 0], [100, "0"], [100, 100], [0, 0]]]}}]})");
  });
  EXPECT_TRUE(contains(e, "feature 0")) << e;
  EXPECT_TRUE(contains(e, "position 1")) << e;
  EXPECT_TRUE(contains(e, "number pair")) << e;
}

TEST(GeoJson, DegreesOutOfRangeSuggestTheUnitsMember) {
  const std::string e = error_of([] {
    parse_lake_geojson(R"({"type": "FeatureCollection", "features": [
      {"type": "Feature", "properties": {}, "geometry": {"type": "Polygon",
       "coordinates": [[[0, 0], [1000, 0], [1000, 1000], [0, 0]]]}}]})");
  });
  EXPECT_TRUE(contains(e, "aquafel:units")) << e;
}

TEST(GeoJson, NoPolygonIsAnError) {
  const std::string e = error_of([] {
    parse_lake_geojson(R"({"type": "FeatureCollection", "features": [
      {"type": "Feature", "properties": {"name": "P"}, "geometry": {"type": "Point",
       "coordinates": [-57.3, -25.3]}}]})");
  });
  EXPECT_TRUE(contains(e, "no Polygon")) << e;
}

TEST(GeoJson, MissingFileIsAnErrorNamingIt) {
  const std::string e = error_of([] { read_lake_geojson("/nonexistent/lake.geojson"); });
  EXPECT_TRUE(contains(e, "/nonexistent/lake.geojson")) << e;
  EXPECT_TRUE(contains(e, "cannot open")) << e;
}

TEST(GeoJson, BundledYpacaraiLoadsAt100mWithInletsInWater) {
  const LakeMap m = load_lake_geojson(kBundled, 100.0);
  EXPECT_EQ(m.name(), "Ypacarai");
  EXPECT_GE(m.num_water(), 5500);
  EXPECT_LE(m.num_water(), 6500);
  const double ew_km = (m.max_water_x() - m.min_water_x() + 1) * m.cell_size_m() / 1000.0;
  const double ns_km = (m.max_water_y() - m.min_water_y() + 1) * m.cell_size_m() / 1000.0;
  EXPECT_GE(ew_km, 9.0);
  EXPECT_LE(ew_km, 11.0);
  EXPECT_GE(ns_km, 14.0);
  EXPECT_LE(ns_km, 16.0);
  for (const char* name : {"Yukyry", "Pirayu", "San Bernardino", "Aregua"}) {
    const NamedPoint* p = m.point(name);
    ASSERT_NE(p, nullptr) << name;
    EXPECT_TRUE(m.is_water(p->position)) << name << " at " << p->position.x << ","
                                         << p->position.y;
  }
  // Orientation: Yukyry (north-west) above and west of Pirayu (south-east); Aregua west of
  // San Bernardino.
  EXPECT_LT(m.point("Yukyry")->position.y, m.point("Pirayu")->position.y);
  EXPECT_LT(m.point("Yukyry")->position.x, m.point("Pirayu")->position.x);
  EXPECT_LT(m.point("Aregua")->position.x, m.point("San Bernardino")->position.x);

  if (std::getenv("AQUAFEL_PRINT_MAP")) {  // ASCII rendering for eyeballing the outline
    std::cout << m.name() << ": " << m.width() << " x " << m.height() << " cells, "
              << m.num_water() << " water\n";
    for (int y = 0; y < m.height(); ++y) {
      std::string row;
      for (int x = 0; x < m.width(); ++x) {
        char c = m.is_water(Cell{x, y}) ? '#' : '.';
        for (const auto& p : m.points())
          if (cell_of(p.position) == Cell{x, y}) c = p.name[0];
        row += c;
      }
      std::cout << row << '\n';
    }
  }
}

TEST(GeoJson, BundledYpacaraiAreaIsAbout60SquareKilometres) {
  const LakeOutline o = read_lake_geojson(kBundled);
  ASSERT_EQ(o.polygons.size(), 1u);
  const double km2 = polygon_area_m2(o.polygons[0]) / 1e6;
  EXPECT_GT(km2, 55.0);
  EXPECT_LT(km2, 65.0);
  EXPECT_GE(o.polygons[0].outer.size(), 40u);
  EXPECT_LE(o.polygons[0].outer.size(), 70u);
}

/// The bundled outline with one vertex moved to latitude 0 (fuzzing found it rasterised into a
/// 2,800 km long map with a 136,763-cell spike, and a mission ran on it).
TEST(GeoJson, VertexAtLatitudeZeroIsRefusedNamingIt) {
  std::string text = read_file(kBundled);
  const std::string vertex = "[-57.375339, -25.307644]";
  const auto at = text.find(vertex);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, vertex.size(), "[-57.375339, 0]");
  const std::string path = ::testing::TempDir() + "aquafel_ypacarai_lat0.geojson";
  std::ofstream(path, std::ios::binary) << text;
  const std::string e = error_of([&] { load_lake_geojson(path, 100.0); });
  std::remove(path.c_str());
  EXPECT_TRUE(contains(e, path + ": ")) << e;
  EXPECT_TRUE(contains(e, "feature 0 (Polygon) outer ring position 17 [-57.375339, 0]")) << e;
  EXPECT_TRUE(contains(e, "200 km")) << e;
}

TEST(GeoJson, OutlineWiderThanTheMaximumExtentIsRefused) {
  const std::string e = error_of([] {
    parse_lake_geojson(R"({"type": "FeatureCollection", "aquafel:units": "metres", "features": [
      {"type": "Feature", "properties": {}, "geometry": {"type": "MultiPolygon", "coordinates": [
        [[[0, 0], [1000, 0], [1000, 1000], [0, 1000], [0, 0]]],
        [[[0, 0], [1000, 0], [1000, 1000], [0, 1000], [0, 0]]],
        [[[0, 0], [300000, 0], [1000, 1000], [0, 0]]]]}}]})",
                       "wide.geojson");
  });
  EXPECT_TRUE(contains(e, "wide.geojson: ")) << e;
  EXPECT_TRUE(contains(e, "feature 0 (MultiPolygon) polygon 2 outer ring position 1 [300000, 0]"))
      << e;
  const LakeOutline ok = parse_lake_geojson(R"({"type": "FeatureCollection",
    "aquafel:units": "metres", "features": [{"type": "Feature", "properties": {}, "geometry":
    {"type": "Polygon", "coordinates": [[[0, 0], [199000, 0], [0, 1000], [0, 0]]]}}]})");
  EXPECT_EQ(ok.polygons.size(), 1u);
}

}  // namespace
}  // namespace aquafel::io
