#include "aquafel/io/geo.hpp"

#include <cpl_conv.h>
#include <ogr_spatialref.h>

#include <cstdio>
#include <mutex>
#include <stdexcept>

namespace aquafel::io {
namespace {

OGRSpatialReference local_srs(double lon0, double lat0) {
  OGRSpatialReference srs;
  if (srs.importFromProj4(local_crs_proj(lon0, lat0).c_str()) != OGRERR_NONE)
    throw std::runtime_error("PROJ: cannot make the local projection about " + std::to_string(lon0) + ", " +
                             std::to_string(lat0));
  srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return srs;
}

/// PROJ transformations both ways between the projection's own lon/lat and its metres.
class ProjProjection : public GeoProjection {
 public:
  ProjProjection(double lon0, double lat0) {
    OGRSpatialReference metres = local_srs(lon0, lat0);
    std::unique_ptr<OGRSpatialReference> geographic(metres.CloneGeogCS());
    geographic->SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    forward_.reset(OGRCreateCoordinateTransformation(geographic.get(), &metres));
    inverse_.reset(OGRCreateCoordinateTransformation(&metres, geographic.get()));
    if (!forward_ || !inverse_) throw std::runtime_error("PROJ: cannot transform lon/lat to the local projection");
  }
  Vec2 to_metres(double lon, double lat) const override {
    std::lock_guard<std::mutex> lock(mu_);  // an OGRCoordinateTransformation is not thread-safe
    double x = lon, y = lat;
    if (!forward_->Transform(1, &x, &y)) throw std::runtime_error("PROJ: cannot project lon/lat " + pair(lon, lat));
    return {x, y};
  }
  void to_lonlat(Vec2 m, double* lon, double* lat) const override {
    std::lock_guard<std::mutex> lock(mu_);
    double x = m.x, y = m.y;
    if (!inverse_->Transform(1, &x, &y)) throw std::runtime_error("PROJ: cannot unproject metres " + pair(m.x, m.y));
    *lon = x;
    *lat = y;
  }

 private:
  static std::string pair(double a, double b) {
    char s[64];
    std::snprintf(s, sizeof s, "(%.7f, %.7f)", a, b);
    return s;
  }
  struct Destroy {
    void operator()(OGRCoordinateTransformation* t) const { OGRCoordinateTransformation::DestroyCT(t); }
  };
  mutable std::mutex mu_;
  std::unique_ptr<OGRCoordinateTransformation, Destroy> forward_, inverse_;
};
}  // namespace

std::string local_crs_proj(double lon0, double lat0) {
  char s[256];
  std::snprintf(s, sizeof s, "+proj=eqc +lat_ts=%.12g +lat_0=%.12g +lon_0=%.12g +x_0=0 +y_0=0 +R=%.1f +units=m +no_defs",
                lat0, lat0, lon0, kEarthRadiusM);
  return s;
}

std::string local_crs_wkt(double lon0, double lat0) {
  const OGRSpatialReference srs = local_srs(lon0, lat0);
  char* wkt = nullptr;
  const char* options[] = {"FORMAT=WKT2_2018", nullptr};
  srs.exportToWkt(&wkt, options);
  std::string out = wkt ? wkt : "";
  CPLFree(wkt);
  return out;
}

std::shared_ptr<const GeoProjection> local_projection(double lon0, double lat0) {
  return std::make_shared<ProjProjection>(lon0, lat0);
}

GeoReference georeference(double lon0, double lat0, double west_m, double north_m) {
  GeoReference g;
  g.lon0_deg = lon0;
  g.lat0_deg = lat0;
  g.west_m = west_m;
  g.north_m = north_m;
  g.projection = local_projection(lon0, lat0);
  return g;
}

}  // namespace aquafel::io
