#include "aquafel/core/water_keeper.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace aquafel {

WaterKeeper::WaterKeeper(const LakeMap& map, ProjectionConfig config)
    : map_(&map), config_(config), safe_(std::size_t(map.width()) * map.height(), 0) {
  if (config_.margin < 0 || config_.inset < 0)
    throw std::invalid_argument("projection margin and inset must be >= 0");
  const int w = map.width(), h = map.height(), m = config_.margin;
  rows_.assign(h, {});
  if (config_.mode == ProjectionMode::kRowShift) {
    const int ylo = map.min_water_y() + m, yhi = map.max_water_y() - m;
    for (int y = std::max(0, ylo); y <= std::min(h - 1, yhi); ++y) {
      int x = 0;
      while (x < w) {
        if (!map.is_water(Cell{x, y})) {
          ++x;
          continue;
        }
        int e = x;
        while (e + 1 < w && map.is_water(Cell{e + 1, y})) ++e;
        if (e - m >= x + m) {
          rows_[y].push_back({x + m, e - m});
          for (int i = x + m; i <= e - m; ++i) safe_[map.flat({i, y})] = 1;
        }
        x = e + 1;
      }
    }
  } else {
    for (Cell c : map.water_cells()) {
      bool ok = true;
      for (int dy = -m; dy <= m && ok; ++dy)
        for (int dx = -m; dx <= m && ok; ++dx) ok = map.is_water(Cell{c.x + dx, c.y + dy});
      if (ok) safe_[map.flat(c)] = 1;
    }
  }
  safe_min_y_ = h;
  safe_max_y_ = -1;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (safe_[map.flat({x, y})]) {
        ++num_safe_;
        safe_min_y_ = std::min(safe_min_y_, y);
        safe_max_y_ = std::max(safe_max_y_, y);
      }
  if (num_safe_ == 0)
    throw std::invalid_argument("map '" + map.name() + "' has no safe cell with a margin of " +
                                std::to_string(m) + " cells");
}

Vec2 WaterKeeper::nearest_safe(Vec2 p) const {
  const Cell c0 = cell_of(p);
  double best = std::numeric_limits<double>::infinity();
  Vec2 out = p;
  const int w = map_->width(), h = map_->height();
  for (int r = 0; r < std::max(w, h) + std::abs(c0.x) + std::abs(c0.y); ++r) {
    if (r - 1 > best) break;  // no cell in ring r can beat the best distance any more
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        if (std::max(std::abs(dx), std::abs(dy)) != r) continue;
        const Cell c{c0.x + dx, c0.y + dy};
        if (!is_safe(c)) continue;
        const Vec2 centre = centre_of(c);
        const double d = distance(centre, p);
        if (d < best) best = d, out = centre;
      }
  }
  return out;
}

Projection WaterKeeper::project(Vec2 p) const {
  const int w = map_->width(), h = map_->height();
  Vec2 q = p;
  if (!std::isfinite(q.x) || !std::isfinite(q.y)) q = {w / 2.0, h / 2.0};
  q.x = std::clamp(q.x, 0.0, w - 1e-9);
  q.y = std::clamp(q.y, 0.0, h - 1e-9);
  if (is_safe(q)) return {q, !(q == p)};
  if (config_.mode == ProjectionMode::kNearestSafe) return {nearest_safe(q), true};
  int y = cell_of(q).y;
  if (rows_[y].empty()) {
    if (y < safe_min_y_) {
      q.y = std::min(safe_min_y_ + config_.inset, safe_max_y_);
    } else if (y > safe_max_y_) {
      q.y = std::max(safe_max_y_ - config_.inset, safe_min_y_);
    }
    y = cell_of(q).y;
    if (rows_[y].empty()) return {nearest_safe(q), true};
  }
  // The safe run of this row nearest to x; move to `inset` cells inside its near edge.
  const auto& runs = rows_[y];
  const Run* run = &runs[0];
  double best = std::numeric_limits<double>::infinity();
  for (const Run& r : runs) {
    const double d = q.x < r.first ? r.first - q.x : (q.x > r.last + 1 ? q.x - r.last - 1 : 0.0);
    if (d < best) best = d, run = &r;
  }
  if (q.x <= run->first)
    q.x = std::min(run->first + config_.inset, run->last);
  else
    q.x = std::max(run->last - config_.inset, run->first);
  return {q, true};
}

Vec2 WaterKeeper::velocity_after(Vec2 v, Vec2 attempted, Vec2 projected) const {
  if (config_.mode == ProjectionMode::kRowShift) return v;
  Vec2 n = attempted - projected;
  const double len = n.norm();
  if (len <= 0) return v;
  n = n * (1.0 / len);
  const double out = v.x * n.x + v.y * n.y;
  return out > 0 ? v - n * (2.0 * out) : v;
}

}  // namespace aquafel
