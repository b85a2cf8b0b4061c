// Segments against land cells, and the way round when a straight step would cross land.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <queue>
#include <unordered_map>
#include <utility>

#include "aquafel/core/map.hpp"
#include "aquafel/core/water_keeper.hpp"

namespace aquafel {

namespace {

/// True when no cell whose interior the segment a -> b crosses is `blocked` (grid traversal,
/// Amanatides & Woo 1987; a pass exactly through a corner goes straight to the diagonal cell).
template <class Blocked>
bool segment_clear(Vec2 a, Vec2 b, const Blocked& blocked) {
  if (!std::isfinite(a.x) || !std::isfinite(a.y) || !std::isfinite(b.x) || !std::isfinite(b.y))
    return false;
  Cell c = cell_of(a);
  if (blocked(c)) return false;
  const double dx = b.x - a.x, dy = b.y - a.y;
  const int sx = dx > 0 ? 1 : (dx < 0 ? -1 : 0), sy = dy > 0 ? 1 : (dy < 0 ? -1 : 0);
  const double inf = std::numeric_limits<double>::infinity();
  // Segment parameter t in [0, 1] at the next vertical / horizontal grid line, and per cell.
  double tx = sx > 0 ? (c.x + 1 - a.x) / dx : (sx < 0 ? (c.x - a.x) / dx : inf);
  double ty = sy > 0 ? (c.y + 1 - a.y) / dy : (sy < 0 ? (c.y - a.y) / dy : inf);
  const double ddx = sx ? 1.0 / std::abs(dx) : inf, ddy = sy ? 1.0 / std::abs(dy) : inf;
  while (std::min(tx, ty) < 1.0) {
    if (tx == ty) {  // through a corner: straight into the diagonal cell
      c.x += sx, c.y += sy;
      tx += ddx, ty += ddy;
    } else if (tx < ty) {
      c.x += sx;
      tx += ddx;
    } else {
      c.y += sy;
      ty += ddy;
    }
    if (blocked(c)) return false;
  }
  return true;
}

}  // namespace

bool segment_on_water(const LakeMap& map, Vec2 a, Vec2 b) {
  return segment_clear(a, b, [&](Cell c) { return !map.is_water(c); });
}

void WaterKeeper::find_islands() {
  // Land 8-connected to the grid's border is shore; the rest of the land is islands.
  const LakeMap& m = *map_;
  const int w = m.width(), h = m.height();
  std::vector<std::uint8_t> shore(std::size_t(w) * h, 0);
  std::vector<Cell> queue;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if ((x == 0 || y == 0 || x == w - 1 || y == h - 1) && !m.is_water(Cell{x, y})) {
        shore[m.flat({x, y})] = 1;
        queue.push_back({x, y});
      }
  for (std::size_t q = 0; q < queue.size(); ++q)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const Cell n{queue[q].x + dx, queue[q].y + dy};
        if (m.in_bounds(n) && !m.is_water(n) && !shore[m.flat(n)]) {
          shore[m.flat(n)] = 1;
          queue.push_back(n);
        }
      }
  island_.assign(shore.size(), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (!m.is_water(Cell{x, y}) && !shore[m.flat({x, y})]) island_[m.flat({x, y})] = 1;
}

bool WaterKeeper::crosses_island(Vec2 a, Vec2 b) const {
  return !segment_clear(a, b, [&](Cell c) { return map_->in_bounds(c) && island_[map_->flat(c)]; });
}

std::vector<Cell> WaterKeeper::safe_route(Cell s, Cell g) const {
  const LakeMap& m = *map_;
  if (!m.in_bounds(s) || !m.in_bounds(g)) return {};
  const auto passable = [&](Cell c) { return c == s || c == g || is_safe(c); };
  const auto octile = [&](Cell c) {
    const int ax = std::abs(c.x - g.x), ay = std::abs(c.y - g.y);
    return std::max(ax, ay) + (std::sqrt(2.0) - 1.0) * std::min(ax, ay);
  };
  // A* with a consistent heuristic; the maps hold only the cells touched (a detour round an
  // island touches the cells near it, not the whole lake). Ties break on the flat index.
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  std::unordered_map<int, double> cost;
  std::unordered_map<int, int> parent;
  cost[m.flat(s)] = 0.0;
  parent[m.flat(s)] = -1;
  open.push({octile(s), m.flat(s)});
  const int goal = m.flat(g);
  bool found = false;
  while (!open.empty()) {
    const auto [f, at] = open.top();
    open.pop();
    const Cell c{at % m.width(), at / m.width()};
    const double g_at = cost[at];
    if (f > g_at + octile(c) + 1e-9) continue;  // a stale entry
    if (at == goal) {
      found = true;
      break;
    }
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const Cell n{c.x + dx, c.y + dy};
        if ((!dx && !dy) || !m.in_bounds(n) || !passable(n)) continue;
        // A diagonal move only between water: its centre-to-centre segment touches the corner.
        if (dx && dy && (!m.is_water(Cell{c.x + dx, c.y}) || !m.is_water(Cell{c.x, c.y + dy})))
          continue;
        const double g_n = g_at + (dx && dy ? std::sqrt(2.0) : 1.0);
        const auto it = cost.find(m.flat(n));
        if (it != cost.end() && it->second <= g_n) continue;
        cost[m.flat(n)] = g_n;
        parent[m.flat(n)] = at;
        open.push({g_n + octile(n), m.flat(n)});
      }
  }
  if (!found) return {};
  std::vector<Cell> route;
  for (int at = goal; at >= 0; at = parent[at]) route.push_back({at % m.width(), at / m.width()});
  std::reverse(route.begin(), route.end());
  return route;
}

Vec2 WaterKeeper::toward(Vec2 from, Vec2 to, double reach) const {
  const double d = distance(from, to);
  if (segment_on_water(*map_, from, to)) return d <= reach ? to : from + (to - from) * (reach / d);
  if (!map_->is_water(from)) return to;  // not on water (never in a mission): nothing to keep
  const std::vector<Cell> route = safe_route(cell_of(from), cell_of(to));
  if (route.size() < 2) return from;
  // The route's cell centres (its last point is `to` itself) in straight sight of `from`.
  Vec2 best = from;
  double along = 0.0;
  Vec2 prev = from;
  for (std::size_t i = 1; i < route.size(); ++i) {
    const Vec2 p = i + 1 == route.size() ? to : centre_of(route[i]);
    along += distance(prev, p);
    prev = p;
    if (along > 2.0 * reach + 2.0) break;  // beyond any point the step could still see
    if (distance(from, p) <= reach && segment_on_water(*map_, from, p)) best = p;
  }
  if (best == from) {
    // Even the first route point is farther than the step: go that way as far as the step goes
    // (the segment to an 8-neighbour's centre stays in water by the no-corner-cutting rule).
    const Vec2 first = centre_of(route[1]);
    const double f = distance(from, first);
    best = f > reach ? from + (first - from) * (reach / f) : first;
  }
  return best;
}

}  // namespace aquafel
