#include "aquafel/core/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace aquafel {
namespace {

constexpr double kMaxCells = 1e8;

/// Number of distinct vertices of a ring: a closing vertex equal to the first is not counted.
std::size_t ring_size(const std::vector<Vec2>& ring) {
  std::size_t n = ring.size();
  if (n >= 2 && ring.front() == ring.back()) --n;
  return n;
}

/// x of every crossing of the horizontal line y = py with the ring's edges. Edges are half-open
/// in y ([min, max)), so horizontal edges contribute nothing and a vertex on the line counts once
/// per side change: the count is always even.
void row_crossings(const std::vector<Vec2>& ring, double py, std::vector<double>& xs) {
  const std::size_t n = ring.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = ring[i];
    const Vec2 b = ring[(i + 1) % n];
    if ((a.y > py) != (b.y > py)) xs.push_back(a.x + (py - a.y) * (b.x - a.x) / (b.y - a.y));
  }
}

/// Sets mark[i] = 1 for each cell centre x0 + (i + 0.5) * cs of the row inside the ring at y = py.
/// Same rule as ring_contains(): inside when an odd number of crossings lie strictly east.
void mark_row(const std::vector<Vec2>& ring, double py, double x0, double cs,
              std::vector<double>& xs, std::vector<std::uint8_t>& mark) {
  xs.clear();
  row_crossings(ring, py, xs);
  if (xs.empty()) return;
  std::sort(xs.begin(), xs.end());
  std::size_t k = 0;  // crossings with x <= centre
  for (std::size_t i = 0; i < mark.size(); ++i) {
    const double cx = x0 + (static_cast<double>(i) + 0.5) * cs;
    while (k < xs.size() && xs[k] <= cx) ++k;
    if (k == xs.size()) break;
    if ((xs.size() - k) % 2 == 1) mark[i] = 1;
  }
}

void check_ring(const std::vector<Vec2>& ring, const std::string& what,
                std::vector<std::string>& problems) {
  const std::size_t n = ring_size(ring);
  if (n < 3)
    problems.push_back(what + " has " + std::to_string(n) + " distinct vertices (need >= 3)");
  for (std::size_t i = 0; i < ring.size(); ++i)
    if (!std::isfinite(ring[i].x) || !std::isfinite(ring[i].y)) {
      problems.push_back(what + " vertex " + std::to_string(i) + " is not finite");
      break;
    }
}

double ring_signed_area(const std::vector<Vec2>& ring) {
  double s = 0.0;
  const std::size_t n = ring.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = ring[i];
    const Vec2 b = ring[(i + 1) % n];
    s += a.x * b.y - b.x * a.y;
  }
  return 0.5 * s;
}

}  // namespace

bool ring_contains(const std::vector<Vec2>& ring, Vec2 p_m) {
  bool inside = false;
  const std::size_t n = ring.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = ring[i];
    const Vec2 b = ring[(i + 1) % n];
    if ((a.y > p_m.y) != (b.y > p_m.y) &&
        p_m.x < a.x + (p_m.y - a.y) * (b.x - a.x) / (b.y - a.y))
      inside = !inside;
  }
  return inside;
}

bool polygon_contains(const Polygon& p, Vec2 p_m) {
  if (!ring_contains(p.outer, p_m)) return false;
  for (const auto& h : p.holes)
    if (ring_contains(h, p_m)) return false;
  return true;
}

double polygon_area_m2(const Polygon& p) {
  double a = std::abs(ring_signed_area(p.outer));
  for (const auto& h : p.holes) a -= std::abs(ring_signed_area(h));
  return a;
}

LakeMap rasterise_lake(const std::vector<Polygon>& lake, const RasterSpec& spec, std::string name,
                       const std::vector<NamedPoint>& points_m) {
  std::vector<std::string> problems;
  if (!(spec.cell_size_m > 0) || !std::isfinite(spec.cell_size_m))
    problems.push_back("cell size must be a positive finite number of metres (got " +
                       std::to_string(spec.cell_size_m) + ")");
  if (!(spec.margin_m >= 0) || !std::isfinite(spec.margin_m))
    problems.push_back("margin must be a finite number of metres >= 0 (got " +
                       std::to_string(spec.margin_m) + ")");
  if (lake.empty()) problems.push_back("no polygon given");
  for (std::size_t k = 0; k < lake.size(); ++k) {
    const std::string pk = "polygon " + std::to_string(k);
    check_ring(lake[k].outer, pk + " outer ring", problems);
    for (std::size_t h = 0; h < lake[k].holes.size(); ++h)
      check_ring(lake[k].holes[h], pk + " hole " + std::to_string(h), problems);
  }
  for (const auto& p : points_m)
    if (!std::isfinite(p.position.x) || !std::isfinite(p.position.y))
      problems.push_back("named point '" + p.name + "' is not finite");
  if (!problems.empty())
    throw std::invalid_argument("rasterise_lake '" + name + "': " + join_problems(problems));

  double min_x = std::numeric_limits<double>::infinity(), max_x = -min_x;
  double min_y = min_x, max_y = -min_x;
  for (const auto& poly : lake)
    for (const Vec2 v : poly.outer) {
      min_x = std::min(min_x, v.x);
      max_x = std::max(max_x, v.x);
      min_y = std::min(min_y, v.y);
      max_y = std::max(max_y, v.y);
    }
  const double cs = spec.cell_size_m;
  const double west = min_x - spec.margin_m;
  const double north = max_y + spec.margin_m;
  // Whole cells, rounding up (with a hair of tolerance so an exact multiple stays exact).
  const double wd = std::max(1.0, std::ceil((max_x - min_x + 2 * spec.margin_m) / cs - 1e-9));
  const double hd = std::max(1.0, std::ceil((max_y - min_y + 2 * spec.margin_m) / cs - 1e-9));
  if (wd * hd > kMaxCells) {
    std::ostringstream msg;
    msg << "rasterise_lake '" << name << "': grid would be " << wd << " x " << hd
        << " cells (more than " << kMaxCells << "); are the coordinates metres and the cell size "
        << cs << " m right?";
    throw std::invalid_argument(msg.str());
  }
  const int width = static_cast<int>(wd);
  const int height = static_cast<int>(hd);

  std::vector<std::uint8_t> water(static_cast<std::size_t>(width) * height, 0);
  std::vector<std::uint8_t> outer(width), hole(width);
  std::vector<double> xs;
  for (int y = 0; y < height; ++y) {
    const double py = north - (y + 0.5) * cs;
    for (const auto& poly : lake) {
      std::fill(outer.begin(), outer.end(), 0);
      mark_row(poly.outer, py, west, cs, xs, outer);
      if (std::find(outer.begin(), outer.end(), 1) == outer.end()) continue;
      std::fill(hole.begin(), hole.end(), 0);
      for (const auto& h : poly.holes) mark_row(h, py, west, cs, xs, hole);
      for (int x = 0; x < width; ++x)
        if (outer[x] && !hole[x]) water[static_cast<std::size_t>(y) * width + x] = 1;
    }
  }
  if (std::find(water.begin(), water.end(), 1) == water.end()) {
    std::ostringstream msg;
    msg << "rasterise_lake '" << name << "': nothing inside: no cell centre lies in the lake "
        << "(outline about " << (max_x - min_x) << " x " << (max_y - min_y)
        << " m for " << cs << " m cells)";
    throw std::invalid_argument(msg.str());
  }

  std::vector<NamedPoint> points;
  points.reserve(points_m.size());
  for (const auto& p : points_m)
    points.push_back({p.name, {(p.position.x - west) / cs, (north - p.position.y) / cs}});
  return LakeMap(width, height, std::move(water), cs, std::move(name), std::move(points));
}

}  // namespace aquafel
