#pragma once
/// Action zones (paper §"Action zones", REFERENCE §6) and the assignment of vehicles to them.
#include <vector>

#include "aquafel/core/map.hpp"

namespace aquafel {

struct ZoneConfig {
  double threshold_fraction = 0.33;  ///< candidate centres: value >= fraction * max(value)
  double length_cells = 100.0;       ///< the lake's "length" of Eq. rad_action, cells
  /// Zone radius for a fleet, cells (Eq. rad_action: rad = length / n_ASVs).
  double radius(int vehicles) const { return length_cells / vehicles; }
  std::vector<std::string> validate() const;
};

struct ActionZones {
  double radius = 0.0;                  ///< cells
  std::vector<int> centre;              ///< water index of each zone's centre (its peak)
  std::vector<double> peak;             ///< field value at the centre
  std::vector<std::vector<int>> cells;  ///< water indices of each zone (ascending)
  std::vector<int> zone_of;             ///< per water index: zone or -1
  std::vector<double> priority;         ///< max_prt = 10 V + 10, minus 10 per zone (Eq. priority)
  int size() const { return static_cast<int>(centre.size()); }
};

/// Zones on a field given on the water cells (water-index order): repeatedly take the highest
/// remaining candidate (first on ties) as a centre and drop the candidates within the radius
/// (<=), until none is left or `max_zones` are found; then each zone, in order, takes every
/// still-unassigned water cell within the radius of its centre.
ActionZones compute_action_zones(const LakeMap& map, const std::vector<double>& field,
                                 int max_zones, double radius, double threshold_fraction);

/// Gives each zone, in order, every still-unassigned water cell within the radius (<=) of its
/// centre: fills `cells` and `zone_of` from `centre` and `radius`. compute_action_zones ends
/// with it, and a receiver of a zone plan (which carries only centres, radius and priorities on
/// the wire) calls it to get the same cells. Throws std::invalid_argument for a centre that is
/// not a water index of the map.
void fill_zone_cells(const LakeMap& map, ActionZones& zones);

/// Greedy assignment (REFERENCE §6): zone z gets floor(V/Z) vehicles, the first V mod Z zones
/// one more; zones in priority order pick the nearest unassigned vehicle (first on ties).
/// `one_per_zone` (MissionConfig::spare_vehicles_explore): each zone gets one vehicle and the
/// others are spare (-1). Returns the zone of each vehicle.
std::vector<int> assign_vehicles(const ActionZones& zones, const LakeMap& map,
                                 const std::vector<Vec2>& positions, bool one_per_zone = false);

}  // namespace aquafel
