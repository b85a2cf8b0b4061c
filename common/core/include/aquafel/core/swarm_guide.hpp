#pragma once
/// Swarm-best bookkeeping shared by the server (fleet swarm, centralized zones) and zone nodes.
#include <vector>

#include "aquafel/core/messages.hpp"

namespace aquafel {

/// Best of a zone's members after an iteration, by the mission's rule. `members` = vehicle ids.
/// Returns false when no member state is known.
bool zone_best(const std::vector<VehicleState>& states, const std::vector<int>& members,
               ZoneBestRule rule, Vec2* best);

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
