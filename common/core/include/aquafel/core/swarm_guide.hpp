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

class LakeMap;

/// `cells` (water indices) by `sd`, highest first; ties by index.
std::vector<int> cells_by_std(const std::vector<int>& cells, const std::vector<double>& sd);

/// The uncertainty targets of spare vehicles after the switch (MissionConfig::
/// spare_target_travel_cost, spare_target_commit), kept from one guidance update to the next.
/// - Free spares are matched pair by pair: the (spare, cell) with the highest std - cost x
///   (highest std) x distance / map diagonal, among `cells` at least target_separation from every
///   target already taken.
/// - With spare_target_commit a spare keeps its target until it is within half the separation of
///   it, or the target's std fell below spare_target_commit x the highest, or it came no closer
///   (by a cell) in kNoProgressUpdates updates: then it gives the target up for good (a boat
///   pinned against a shore on the way; in real time it would stall and stop).
class SpareTargets {
 public:
  static constexpr int kNoProgressUpdates = 4;
  /// Targets for every vehicle (index = vehicle id): the spares' as above, the others' the
  /// highest-std cell. `sd` is indexed by water cell, `cells` are the eligible water cells
  /// (non-empty), `positions` every vehicle's.
  std::vector<Vec2> update(const LakeMap& map, const std::vector<int>& cells, const std::vector<double>& sd,
                           const std::vector<Vec2>& positions, const std::vector<int>& spares,
                           const MissionConfig& m);
  /// The water cell a vehicle keeps as its target (-1: none).
  int kept(int vehicle) const;
  /// Targets a vehicle gave up.
  const std::vector<Vec2>& given_up(int vehicle) const;

 private:
  std::vector<int> target_;
  std::vector<double> closest_;
  std::vector<int> stuck_;
  std::vector<std::vector<Vec2>> given_up_;
};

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
