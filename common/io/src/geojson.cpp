#include "aquafel/io/geojson.hpp"

#include "aquafel/io/geo.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace aquafel::io {
namespace {

using nlohmann::json;

/// Everything wrong with the input becomes "<source>: <what>".
class Context {
 public:
  explicit Context(std::string source) : source_(std::move(source)) {}
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(source_ + ": " + what);
  }
  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

std::string short_dump(const json& j) {
  std::string s = j.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

/// One GeoJSON position -> (x, y) as given (lon/lat or metres).
Vec2 read_position(const json& pos, bool lonlat, const Context& ctx, const std::string& where) {
  if (!pos.is_array() || pos.size() < 2 || pos.size() > 3 ||
      !std::all_of(pos.begin(), pos.end(), [](const json& v) { return v.is_number(); }))
    ctx.fail(where + " is not a number pair [x, y] (got " + short_dump(pos) + ")");
  const Vec2 v{pos[0].get<double>(), pos[1].get<double>()};
  if (!std::isfinite(v.x) || !std::isfinite(v.y)) ctx.fail(where + " is not finite");
  if (lonlat && (std::abs(v.x) > 180.0 || std::abs(v.y) > 90.0))
    ctx.fail(where + " " + short_dump(pos) +
             " is not a [longitude, latitude] in degrees (for local metres set "
             "\"aquafel:units\": \"metres\")");
  return v;
}

/// A linear ring: >= 4 positions, first == last. Returned open (closing position dropped).
std::vector<Vec2> read_ring(const json& ring, bool lonlat, const Context& ctx,
                            const std::string& where) {
  if (!ring.is_array()) ctx.fail(where + " is not an array of positions");
  std::vector<Vec2> out;
  out.reserve(ring.size());
  for (std::size_t k = 0; k < ring.size(); ++k)
    out.push_back(read_position(ring[k], lonlat, ctx, where + " position " + std::to_string(k)));
  if (out.size() < 4)
    ctx.fail(where + " has " + std::to_string(out.size()) +
             " positions (a closed linear ring needs >= 4)");
  if (!(out.front() == out.back()))
    ctx.fail(where + " is not closed (first position " + short_dump(ring.front()) +
             " != last " + short_dump(ring.back()) + ")");
  out.pop_back();
  return out;
}

Polygon read_polygon(const json& rings, bool lonlat, const Context& ctx,
                     const std::string& where) {
  if (!rings.is_array() || rings.empty())
    ctx.fail(where + " coordinates must be a non-empty array of linear rings");
  Polygon p;
  p.outer = read_ring(rings[0], lonlat, ctx, where + " outer ring");
  for (std::size_t r = 1; r < rings.size(); ++r)
    p.holes.push_back(read_ring(rings[r], lonlat, ctx, where + " hole " + std::to_string(r - 1)));
  return p;
}

std::string km(double metres) {
  std::ostringstream o;
  o << std::setprecision(4) << metres / 1000.0 << " km";
  return o.str();
}

/// Refuses outer rings whose bounding box spans more than kMaxLakeExtentM (usually one vertex
/// typed wrong, e.g. a latitude of 0): names the vertex farthest from the median of all outer
/// vertices. `metres` are the projected rings, `given` the same rings as in the file.
void check_extent(const std::vector<Polygon>& metres, const std::vector<std::vector<Vec2>>& given,
                  const std::vector<std::string>& where, const Context& ctx) {
  std::vector<double> xs, ys;
  for (const auto& p : metres)
    for (const Vec2 v : p.outer) xs.push_back(v.x), ys.push_back(v.y);
  const auto [x0, x1] = std::minmax_element(xs.begin(), xs.end());
  const auto [y0, y1] = std::minmax_element(ys.begin(), ys.end());
  const double w = *x1 - *x0, h = *y1 - *y0;
  if (w <= kMaxLakeExtentM && h <= kMaxLakeExtentM) return;
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  const double mx = median(xs), my = median(ys);
  std::size_t pi = 0, vi = 0;
  double far = -1.0;
  for (std::size_t i = 0; i < metres.size(); ++i)
    for (std::size_t k = 0; k < metres[i].outer.size(); ++k) {
      const Vec2 v = metres[i].outer[k];
      const double d = std::max(std::abs(v.x - mx), std::abs(v.y - my));
      if (d > far) far = d, pi = i, vi = k;
    }
  std::ostringstream pos;
  pos << std::setprecision(9) << "[" << given[pi][vi].x << ", " << given[pi][vi].y << "]";
  ctx.fail("the lake outline spans " + km(w) + " east-west x " + km(h) +
           " north-south, more than the " + km(kMaxLakeExtentM) +
           " a lake map may span: " + where[pi] + " outer ring position " + std::to_string(vi) +
           " " + pos.str() + " lies " + km(far) + " from the middle of the other vertices");
}

std::string default_name(const std::string& source) {
  if (source.empty() || source.front() == '<') return "lake";
  const std::string stem = std::filesystem::path(source).stem().string();
  return stem.empty() ? "lake" : stem;
}

}  // namespace

LakeOutline parse_lake_geojson(const std::string& text, const std::string& source) {
  const Context ctx(source);
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    ctx.fail("invalid JSON at byte " + std::to_string(e.byte) + ": " + e.what());
  }
  if (!root.is_object()) ctx.fail("top level is not a JSON object (expected a FeatureCollection)");
  const auto type = root.find("type");
  if (type != root.end() && !(type->is_string() && *type == "FeatureCollection"))
    ctx.fail("top-level \"type\" is " + short_dump(*type) + ", expected \"FeatureCollection\"");

  bool lonlat = true;
  if (const auto units = root.find("aquafel:units"); units != root.end()) {
    const std::string u = units->is_string() ? units->get<std::string>() : std::string();
    if (u == "metres" || u == "meters")
      lonlat = false;
    else if (u != "degrees")
      ctx.fail("\"aquafel:units\" is " + short_dump(*units) +
               ", expected \"metres\" or \"degrees\"");
  }

  const auto features = root.find("features");
  if (features == root.end()) ctx.fail("missing \"features\" (not a FeatureCollection)");
  if (!features->is_array()) ctx.fail("\"features\" is not an array");

  LakeOutline out;
  out.projected_from_lonlat = lonlat;
  if (const auto name = root.find("name"); name != root.end() && name->is_string())
    out.name = name->get<std::string>();
  else
    out.name = default_name(source);

  std::vector<std::string> polygon_where;  ///< per polygon, its feature for error messages
  for (std::size_t i = 0; i < features->size(); ++i) {
    const json& f = (*features)[i];
    const std::string fi = "feature " + std::to_string(i);
    if (!f.is_object()) ctx.fail(fi + " is not a JSON object");
    const auto geom = f.find("geometry");
    if (geom == f.end()) ctx.fail(fi + " has no \"geometry\"");
    if (geom->is_null()) continue;  // RFC 7946 3.2: unlocated feature
    if (!geom->is_object()) ctx.fail(fi + " \"geometry\" is not an object");
    const auto gt = geom->find("type");
    if (gt == geom->end() || !gt->is_string()) ctx.fail(fi + " geometry has no \"type\" string");
    const std::string gtype = gt->get<std::string>();
    if (gtype != "Polygon" && gtype != "MultiPolygon" && gtype != "Point")
      ctx.fail(fi + " has unsupported geometry type \"" + gtype +
               "\" (expected Polygon, MultiPolygon or Point)");
    const auto coords = geom->find("coordinates");
    if (coords == geom->end()) ctx.fail(fi + " (" + gtype + ") has no \"coordinates\"");
    const std::string where = fi + " (" + gtype + ")";

    if (gtype == "Polygon") {
      out.polygons.push_back(read_polygon(*coords, lonlat, ctx, where));
      polygon_where.push_back(where);
    } else if (gtype == "MultiPolygon") {
      if (!coords->is_array() || coords->empty())
        ctx.fail(where + " coordinates must be a non-empty array of polygons");
      for (std::size_t k = 0; k < coords->size(); ++k) {
        polygon_where.push_back(where + " polygon " + std::to_string(k));
        out.polygons.push_back(read_polygon((*coords)[k], lonlat, ctx, polygon_where.back()));
      }
    } else {  // Point
      const Vec2 p = read_position(*coords, lonlat, ctx, where + " position");
      const auto props = f.find("properties");
      if (props == f.end() || !props->is_object()) continue;
      const auto name = props->find("name");
      if (name == props->end() || !name->is_string()) continue;
      out.points_m.push_back({name->get<std::string>(), p});
    }
  }
  if (out.polygons.empty()) ctx.fail("no Polygon or MultiPolygon feature: the lake is missing");
  std::vector<std::vector<Vec2>> given;  ///< outer rings in the file's units
  for (const auto& p : out.polygons) given.push_back(p.outer);

  if (lonlat) {
    double min_lon = std::numeric_limits<double>::infinity(), max_lon = -min_lon;
    double min_lat = min_lon, max_lat = -min_lon;
    for (const auto& p : out.polygons)
      for (const Vec2 v : p.outer) {
        min_lon = std::min(min_lon, v.x);
        max_lon = std::max(max_lon, v.x);
        min_lat = std::min(min_lat, v.y);
        max_lat = std::max(max_lat, v.y);
      }
    out.lon0_deg = 0.5 * (min_lon + max_lon);
    out.lat0_deg = 0.5 * (min_lat + max_lat);
    const auto projection = local_projection(out.lon0_deg, out.lat0_deg);
    const auto project = [&](Vec2& v) { v = projection->to_metres(v.x, v.y); };
    for (auto& p : out.polygons) {
      for (auto& v : p.outer) project(v);
      for (auto& h : p.holes)
        for (auto& v : h) project(v);
    }
    for (auto& p : out.points_m) project(p.position);
  }
  check_extent(out.polygons, given, polygon_where, ctx);
  return out;
}

LakeOutline read_lake_geojson(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open file (" + std::strerror(errno) + ")");
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) throw std::runtime_error(path + ": read error");
  return parse_lake_geojson(buf.str(), path);
}

LakeMap load_lake_geojson(const std::string& path, const RasterSpec& spec) {
  LakeOutline outline = read_lake_geojson(path);
  try {
    LakeMap map = rasterise_lake(outline.polygons, spec, outline.name, outline.points_m);
    if (outline.projected_from_lonlat) {
      // The grid's top-left corner, as rasterise_lake places it (bounding box + margin).
      double west = 1e300, north = -1e300;
      for (const auto& poly : outline.polygons)
        for (const auto& v : poly.outer) west = std::min(west, v.x), north = std::max(north, v.y);
      map.set_georeference(georeference(outline.lon0_deg, outline.lat0_deg, west - spec.margin_m, north + spec.margin_m));
    }
    return map;
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

LakeMap load_lake_geojson(const std::string& path, double cell_size_m) {
  RasterSpec spec;
  spec.cell_size_m = cell_size_m;
  return load_lake_geojson(path, spec);
}

}  // namespace aquafel::io
