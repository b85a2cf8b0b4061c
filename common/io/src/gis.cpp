#include "aquafel/io/gis.hpp"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <gdal_alg.h>
#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "aquafel/io/geo.hpp"

namespace aquafel::io {
namespace {

void register_gdal() {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
}

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  const char* gdal = CPLGetLastErrorMsg();
  throw std::runtime_error(path + ": " + what + (gdal && *gdal ? std::string(" (GDAL: ") + gdal + ")" : ""));
}

struct CloseDataset {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};
using Dataset = std::unique_ptr<GDALDataset, CloseDataset>;

GDALDriver* driver(const char* name, const std::string& path) {
  register_gdal();
  GDALDriver* d = GetGDALDriverManager()->GetDriverByName(name);
  if (!d) fail(path, std::string("GDAL has no ") + name + " driver");
  return d;
}

/// Continuous cell coordinates -> the GeoJSON's coordinates: WGS84 lon/lat with a georeference,
/// else local metres (x = column * cell, y = -row * cell).
struct Placement {
  const LakeMap* map;
  bool geographic() const { return map->georeference() && map->georeference()->projection; }
  void place(double cx, double cy, double* x, double* y) const {
    if (geographic()) {
      map->lonlat_from_cells({cx, cy}, x, y);
    } else {
      *x = cx * map->cell_size_m();
      *y = -cy * map->cell_size_m();
    }
  }
  void place(OGRLineString& line) const {
    for (int i = 0; i < line.getNumPoints(); ++i) {
      double x = 0, y = 0;
      place(line.getX(i), line.getY(i), &x, &y);
      line.setPoint(i, x, y);
    }
  }
};

/// A new GeoJSON file (RFC 7946 when the map is georeferenced) with one layer.
Dataset create_geojson(const std::string& path, const Placement& where, OGRLayer** layer, const char* name,
                       OGRwkbGeometryType type) {
  std::error_code ec;
  std::filesystem::remove(path, ec);  // the GeoJSON driver does not overwrite
  Dataset ds(driver("GeoJSON", path)->Create(path.c_str(), 0, 0, 0, GDT_Unknown, nullptr));
  if (!ds) fail(path, "cannot create the GeoJSON file");
  OGRSpatialReference wgs84;
  wgs84.SetWellKnownGeogCS("WGS84");
  wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  char** options = nullptr;
  if (where.geographic()) options = CSLSetNameValue(options, "RFC7946", "YES");
  *layer = ds->CreateLayer(name, where.geographic() ? &wgs84 : nullptr, type, options);
  CSLDestroy(options);
  if (!*layer) fail(path, std::string("cannot create the layer ") + name);
  return ds;
}

void add_field(OGRLayer* layer, const char* name, OGRFieldType type, const std::string& path) {
  OGRFieldDefn f(name, type);
  if (layer->CreateField(&f) != OGRERR_NONE) fail(path, std::string("cannot add the field ") + name);
}

void add_feature(OGRLayer* layer, OGRFeature* f, const std::string& path) {
  const OGRErr e = layer->CreateFeature(f);
  OGRFeature::DestroyFeature(f);
  if (e != OGRERR_NONE) fail(path, "cannot write a feature");
}
}  // namespace

void write_geotiff(const std::string& path, const LakeMap& map, const std::vector<double>& values,
                   const std::string& name) {
  if (static_cast<int>(values.size()) != map.num_water())
    throw std::runtime_error(path + ": " + std::to_string(values.size()) + " values for " +
                             std::to_string(map.num_water()) + " water cells");
  const int w = map.width(), h = map.height();
  std::vector<float> pixels(static_cast<std::size_t>(w) * h, kGisNoData);
  const auto& cells = map.water_cells();
  for (std::size_t i = 0; i < cells.size(); ++i) pixels[map.flat(cells[i])] = static_cast<float>(values[i]);
  char** options = CSLSetNameValue(nullptr, "COMPRESS", "DEFLATE");
  Dataset ds(driver("GTiff", path)->Create(path.c_str(), w, h, 1, GDT_Float32, options));
  CSLDestroy(options);
  if (!ds) fail(path, "cannot create the GeoTIFF");
  const double cell = map.cell_size_m();
  const GeoReference* g = map.georeference();
  double transform[6] = {g ? g->west_m : 0.0, cell, 0.0, g ? g->north_m : 0.0, 0.0, -cell};
  if (ds->SetGeoTransform(transform) != CE_None) fail(path, "cannot set the geotransform");
  if (g && ds->SetProjection(local_crs_wkt(g->lon0_deg, g->lat0_deg).c_str()) != CE_None)
    fail(path, "cannot set the CRS");
  GDALRasterBand* band = ds->GetRasterBand(1);
  band->SetNoDataValue(kGisNoData);
  band->SetDescription(name.c_str());
  if (band->RasterIO(GF_Write, 0, 0, w, h, pixels.data(), w, h, GDT_Float32, 0, 0) != CE_None)
    fail(path, "cannot write the pixels");
  ds->SetMetadataItem("AQUAFEL_MAP", map.name().c_str());
  ds.reset();  // GDALClose writes the file
  if (CPLGetLastErrorType() == CE_Failure) fail(path, "cannot finish the GeoTIFF");
}

void write_zones_geojson(const std::string& path, const LakeMap& map, const ZonePlan& plan) {
  const ActionZones& z = plan.zones;
  // The zones as a raster of zone indices in cell coordinates, polygonised by GDAL.
  const int w = map.width(), h = map.height();
  std::vector<std::int32_t> ids(static_cast<std::size_t>(w) * h, -1);
  const auto& cells = map.water_cells();
  for (std::size_t i = 0; i < cells.size() && i < z.zone_of.size(); ++i) ids[map.flat(cells[i])] = z.zone_of[i];
  Dataset raster(driver("MEM", path)->Create("", w, h, 1, GDT_Int32, nullptr));
  if (!raster) fail(path, "cannot make the zone raster");
  double identity[6] = {0.0, 1.0, 0.0, 0.0, 0.0, 1.0};  // pixel = continuous cell coordinates
  raster->SetGeoTransform(identity);
  GDALRasterBand* band = raster->GetRasterBand(1);
  if (band->RasterIO(GF_Write, 0, 0, w, h, ids.data(), w, h, GDT_Int32, 0, 0) != CE_None)
    fail(path, "cannot fill the zone raster");
  Dataset shapes(driver("Memory", path)->Create("", 0, 0, 0, GDT_Unknown, nullptr));
  if (!shapes) fail(path, "cannot make the polygon layer");
  OGRLayer* polygons = shapes->CreateLayer("cells", nullptr, wkbPolygon, nullptr);
  add_field(polygons, "zone", OFTInteger, path);
  if (GDALPolygonize(band, nullptr, OGRLayer::ToHandle(polygons), 0, nullptr, nullptr, nullptr) != CE_None)
    fail(path, "cannot polygonise the zones");
  std::map<int, OGRMultiPolygon> outline;
  polygons->ResetReading();
  for (OGRFeature* f; (f = polygons->GetNextFeature()) != nullptr; OGRFeature::DestroyFeature(f)) {
    const int zone = f->GetFieldAsInteger(0);
    if (zone < 0 || !f->GetGeometryRef()) continue;
    outline[zone].addGeometry(f->GetGeometryRef());
  }

  const Placement where{&map};
  OGRLayer* layer = nullptr;
  Dataset out = create_geojson(path, where, &layer, "zones", wkbMultiPolygon);
  add_field(layer, "zone", OFTInteger, path);
  add_field(layer, "priority", OFTReal, path);
  add_field(layer, "peak", OFTReal, path);
  add_field(layer, "centre_x", OFTReal, path);
  add_field(layer, "centre_y", OFTReal, path);
  add_field(layer, "radius_m", OFTReal, path);
  add_field(layer, "cells", OFTInteger, path);
  add_field(layer, "vehicles", OFTIntegerList, path);
  for (int k = 0; k < z.size(); ++k) {
    OGRFeature* f = OGRFeature::CreateFeature(layer->GetLayerDefn());
    f->SetField("zone", k);
    if (k < static_cast<int>(z.priority.size())) f->SetField("priority", z.priority[k]);
    if (k < static_cast<int>(z.peak.size())) f->SetField("peak", z.peak[k]);
    const Cell c = cells[static_cast<std::size_t>(z.centre[k])];
    f->SetField("centre_x", c.x + 0.5);
    f->SetField("centre_y", c.y + 0.5);
    f->SetField("radius_m", z.radius * map.cell_size_m());
    f->SetField("cells", k < static_cast<int>(z.cells.size()) ? static_cast<int>(z.cells[k].size()) : 0);
    std::vector<int> vehicles;
    for (std::size_t v = 0; v < plan.assignment.size(); ++v)
      if (plan.assignment[v] == k) vehicles.push_back(static_cast<int>(v));
    f->SetField("vehicles", static_cast<int>(vehicles.size()), vehicles.data());
    OGRMultiPolygon shape = outline[k];
    for (auto* poly : shape) {
      where.place(*poly->getExteriorRing());
      for (int r = 0; r < poly->getNumInteriorRings(); ++r) where.place(*poly->getInteriorRing(r));
    }
    f->SetGeometry(&shape);
    add_feature(layer, f, path);
  }
}

void write_tracks_geojson(const std::string& path, const LakeMap& map,
                          const std::vector<std::vector<Vec2>>& tracks, const std::vector<Sample>& samples) {
  const Placement where{&map};
  OGRLayer* layer = nullptr;
  Dataset out = create_geojson(path, where, &layer, "tracks", wkbUnknown);
  add_field(layer, "kind", OFTString, path);
  add_field(layer, "vehicle", OFTInteger, path);
  add_field(layer, "distance_km", OFTReal, path);
  add_field(layer, "seq", OFTInteger64, path);
  add_field(layer, "value", OFTReal, path);
  for (std::size_t v = 0; v < tracks.size(); ++v) {
    OGRLineString line;
    double length = 0.0;
    for (std::size_t i = 0; i < tracks[v].size(); ++i) {
      line.addPoint(tracks[v][i].x, tracks[v][i].y);
      if (i) length += distance(tracks[v][i], tracks[v][i - 1]);
    }
    where.place(line);
    OGRFeature* f = OGRFeature::CreateFeature(layer->GetLayerDefn());
    f->SetField("kind", "track");
    f->SetField("vehicle", static_cast<int>(v));
    f->SetField("distance_km", length * map.cell_size_m() / 1000.0);
    f->SetGeometry(&line);
    add_feature(layer, f, path);
  }
  for (const Sample& s : samples) {
    double x = 0, y = 0;
    where.place(s.position.x, s.position.y, &x, &y);
    OGRPoint p(x, y);
    OGRFeature* f = OGRFeature::CreateFeature(layer->GetLayerDefn());
    f->SetField("kind", "sample");
    f->SetField("vehicle", s.vehicle);
    f->SetField("seq", static_cast<GIntBig>(s.seq));
    f->SetField("value", s.value);
    f->SetGeometry(&p);
    add_feature(layer, f, path);
  }
}

}  // namespace aquafel::io
