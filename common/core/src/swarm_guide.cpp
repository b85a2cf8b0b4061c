#include "aquafel/core/swarm_guide.hpp"

#include <algorithm>
#include <cmath>

#include "aquafel/core/map.hpp"

namespace aquafel {

Coefficients zone_coefficients(const MissionConfig& m, const std::vector<Vec2>& zone_samples,
                               Vec2 peak) {
  bool pinned = false;
  for (Vec2 p : zone_samples)
    if (distance(p, peak) <= m.peak_pin_radius) {
      pinned = true;
      break;
    }
  Coefficients c = m.exploit;
  if (pinned && m.zone_map_after_peak) {
    c = m.explore;
    c.c4 = m.exploit.c4;
  } else if (!pinned) {
    c.c1 *= m.seek_memory_weight;
    c.c2 *= m.seek_memory_weight;
  }
  return c;
}

bool zone_best(const std::vector<VehicleState>& states, const std::vector<int>& members,
               ZoneBestRule rule, Vec2* best) {
  const VehicleState* pick = nullptr;
  for (int v : members) {
    if (v < 0 || v >= static_cast<int>(states.size())) continue;
    const VehicleState& s = states[v];
    if (!pick) {
      pick = &s;
      continue;
    }
    const bool better = rule == ZoneBestRule::kBestCurrentMember ? s.reading > pick->reading
                                                                 : s.pbest_value > pick->pbest_value;
    if (better) pick = &s;
  }
  if (!pick) return false;
  *best = pick->pbest;
  return true;
}

std::vector<int> cells_by_std(const std::vector<int>& cells, const std::vector<double>& sd) {
  std::vector<int> order = cells;
  std::sort(order.begin(), order.end(), [&](int a, int b) { return sd[a] > sd[b] || (sd[a] == sd[b] && a < b); });
  return order;
}

int SpareTargets::kept(int vehicle) const {
  return vehicle >= 0 && vehicle < static_cast<int>(target_.size()) ? target_[static_cast<std::size_t>(vehicle)] : -1;
}

const std::vector<Vec2>& SpareTargets::given_up(int vehicle) const {
  static const std::vector<Vec2> none;
  return vehicle >= 0 && vehicle < static_cast<int>(given_up_.size()) ? given_up_[static_cast<std::size_t>(vehicle)] : none;
}

std::vector<Vec2> SpareTargets::update(const LakeMap& map, const std::vector<int>& cells, const std::vector<double>& sd,
                                       const std::vector<Vec2>& positions, const std::vector<int>& spares,
                                       const MissionConfig& m) {
  const int nv = static_cast<int>(positions.size());
  // Cells by std, highest first: a score is at most the cell's std, so a round's scan below stops
  // at the first cell whose std is below the best score found.
  const std::vector<int> order = cells_by_std(cells, sd);
  const int top_cell = order.front();
  const double top = std::max(0.0, sd[top_cell]);
  const double sep = m.target_separation;
  const double cost = m.spare_target_travel_cost * top /
                      std::hypot(static_cast<double>(map.width()), static_cast<double>(map.height()));
  std::vector<Vec2> out(nv, map.water_position(top_cell));
  const std::size_t n = static_cast<std::size_t>(nv);
  target_.resize(n, -1);
  closest_.resize(n, 0.0);
  stuck_.resize(n, 0);
  given_up_.resize(n);
  std::vector<Vec2> taken;
  std::vector<int> free;
  for (int v = 0; v < nv; ++v) {
    const std::size_t u = static_cast<std::size_t>(v);
    int& t = target_[u];
    const bool spare = std::find(spares.begin(), spares.end(), v) != spares.end();
    if (!spare || m.spare_target_commit <= 0.0) t = -1;
    if (t >= 0) {
      const double d = distance(positions[u], map.water_position(t));
      if (d <= 0.5 * sep || sd[t] < m.spare_target_commit * top) {
        t = -1;
      } else if (d < closest_[u] - 1.0) {
        closest_[u] = d;
        stuck_[u] = 0;
      } else if (++stuck_[u] >= kNoProgressUpdates) {
        given_up_[u].push_back(map.water_position(t));
        t = -1;
      }
    }
    if (!spare) continue;
    if (t >= 0) {
      out[u] = map.water_position(t);
      taken.push_back(out[u]);
    } else {
      free.push_back(v);
    }
  }
  auto near_any = [sep](Vec2 p, const std::vector<Vec2>& qs) {
    for (const Vec2& q : qs)
      if (distance(p, q) < sep) return true;
    return false;
  };
  while (!free.empty()) {
    int bf = -1, bi = -1;
    double best = -1e300;
    for (int i : order) {
      if (sd[i] < best) break;
      const Vec2 p = map.water_position(i);
      if (near_any(p, taken)) continue;
      for (int f = 0; f < static_cast<int>(free.size()); ++f) {
        const std::size_t u = static_cast<std::size_t>(free[f]);
        if (near_any(p, given_up_[u])) continue;
        const double score = sd[i] - cost * distance(positions[u], p);
        if (score > best) best = score, bf = f, bi = i;
      }
    }
    if (bf < 0) break;  // no cell clear of the others: the rest go to the highest std
    const std::size_t u = static_cast<std::size_t>(free[bf]);
    out[u] = map.water_position(bi);
    taken.push_back(out[u]);
    if (m.spare_target_commit > 0.0) {
      target_[u] = bi;
      closest_[u] = distance(positions[u], out[u]);
      stuck_[u] = 0;
    }
    free.erase(free.begin() + bf);
  }
  return out;
}

}  // namespace aquafel
