#include "aquafel/core/swarm_guide.hpp"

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

}  // namespace aquafel
