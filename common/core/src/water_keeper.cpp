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
  find_islands();
  if (num_safe_ == 0)
    throw std::invalid_argument("map '" + map.name() + "' has no safe cell with a margin of " +
                                std::to_string(m) + " cells");
}

std::vector<int> WaterKeeper::safe_subset(const std::vector<int>& idx) const {
  std::vector<int> keep;
  for (int i : idx)
    if (is_safe(map_->water_cells()[i])) keep.push_back(i);
  return keep.empty() ? idx : keep;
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

Vec2 WaterKeeper::slide(Vec2 from, Vec2 attempted) const {
  if (is_safe(attempted)) return attempted;
  const Vec2 d = attempted - from;
  const Vec2 cands[6] = {from + Vec2{d.x, 0.0},       from + Vec2{0.0, d.y},
                         from + d * 0.5,              from + Vec2{d.x * 0.5, 0.0},
                         from + Vec2{0.0, d.y * 0.5}, from};
  double best = 0.0;
  const Vec2* pick = nullptr;
  for (const Vec2& c : cands) {
    if (!is_safe(c)) continue;
    const Vec2 m = c - from;
    const double progress = m.x * d.x + m.y * d.y;
    if (progress > best) best = progress, pick = &c;
  }
  return pick ? *pick : (is_safe(from) ? from : nearest_safe(attempted));
}

Vec2 WaterKeeper::path_step(Vec2 from, Vec2 goal, double max_len) const {
  const int w = map_->width(), h = map_->height();
  Cell g = cell_of(is_safe(goal) ? goal : nearest_safe(goal));
  const Cell s = cell_of(from);
  if (!is_safe(s) || !is_safe(g)) return from;
  std::vector<int> dist(std::size_t(w) * h, -1);
  std::vector<Cell> queue{g};
  dist[map_->flat(g)] = 0;
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const Cell c = queue[q];
    if (c == s) break;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const Cell n{c.x + dx, c.y + dy};
        if ((dx || dy) && is_safe(n) && dist[map_->flat(n)] < 0) {
          dist[map_->flat(n)] = dist[map_->flat(c)] + 1;
          queue.push_back(n);
        }
      }
  }
  if (dist[map_->flat(s)] < 0) return from;
  Cell c = s;
  Vec2 at = from;
  double used = 0.0;
  while (used < max_len && dist[map_->flat(c)] > 0) {
    Cell next = c;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const Cell n{c.x + dx, c.y + dy};
        if (is_safe(n) && dist[map_->flat(n)] >= 0 && dist[map_->flat(n)] < dist[map_->flat(next)])
          next = n;
      }
    if (next == c) break;
    const Vec2 target = centre_of(next);
    const double step = distance(at, target);
    if (used + step > max_len) {
      at = at + (target - at) * ((max_len - used) / step);
      break;
    }
    used += step;
    at = target;
    c = next;
  }
  return is_safe(at) ? at : from;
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
