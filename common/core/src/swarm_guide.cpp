#include "aquafel/core/swarm_guide.hpp"

namespace aquafel {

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
