#pragma once
/// Swarm-best bookkeeping shared by the server (fleet swarm, centralized zones) and zone nodes.
#include <vector>

#include "aquafel/core/messages.hpp"
#include "aquafel/core/mission.hpp"

namespace aquafel {

/// Best of a zone's members after an iteration, by the mission's rule. `members` = vehicle ids.
/// Returns false when no member state is known.
bool zone_best(const std::vector<VehicleState>& states, const std::vector<int>& members,
               ZoneBestRule rule, Vec2* best);

/// A zone sub-swarm's coefficients: the exploitation ones; with `zone_map_after_peak`, once one
/// of the zone's samples (`zone_samples`, positions) lies within `peak_pin_radius` of the zone's
/// estimated peak, the exploration c1, c2, c3 with the exploitation c4 (the sub-swarm maps its
/// zone, still drawn to the peak). Until then c1 and c2 are scaled by `seek_memory_weight`.
Coefficients zone_coefficients(const MissionConfig& m, const std::vector<Vec2>& zone_samples,
                               Vec2 peak);

/// Fleet best: the highest reading ever seen (strictly greater replaces), in vehicle order.
struct FleetBest {
  bool valid = false;
  Vec2 position;
  double value = 0.0;
  void update(const VehicleState& s) {
    if (!valid || s.reading > value) {
      valid = true;
      position = s.position;
      value = s.reading;
    }
  }
};

}  // namespace aquafel
