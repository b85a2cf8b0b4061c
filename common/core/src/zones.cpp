#include "aquafel/core/zones.hpp"

#include "aquafel/core/messages.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace aquafel {

std::vector<std::string> ZoneConfig::validate() const {
  std::vector<std::string> p;
  if (!(threshold_fraction >= 0 && threshold_fraction <= 1))
    p.push_back("zones.threshold_fraction must be in [0, 1]");
  if (!(length_cells > 0)) p.push_back("zones.length must be > 0");
  return p;
}

ActionZones compute_action_zones(const LakeMap& map, const std::vector<double>& field,
                                 int max_zones, double radius, double threshold_fraction) {
  const int n = map.num_water();
  if (static_cast<int>(field.size()) != n)
    throw std::invalid_argument("action zones: field has " + std::to_string(field.size()) +
                                " values for " + std::to_string(n) + " water cells");
  ActionZones z;
  z.radius = radius;
  const auto& cells = map.water_cells();
  const double fmax = *std::max_element(field.begin(), field.end());
  const double thr = threshold_fraction * fmax;
  std::vector<int> cand;
  for (int i = 0; i < n; ++i)
    if (field[i] >= thr) cand.push_back(i);
  const double r2 = radius * radius;
  auto within = [&](int a, int b) {
    const double dx = cells[a].x - cells[b].x, dy = cells[a].y - cells[b].y;
    return dx * dx + dy * dy <= r2;
  };
  while (!cand.empty() && z.size() < max_zones) {
    int best = cand[0];
    for (int i : cand)
      if (field[i] > field[best]) best = i;
    z.centre.push_back(best);
    z.peak.push_back(field[best]);
    cand.erase(std::remove_if(cand.begin(), cand.end(), [&](int i) { return within(i, best); }),
               cand.end());
  }
  const int vehicles_equiv = max_zones;
  for (int k = 0; k < z.size(); ++k) z.priority.push_back(10.0 * vehicles_equiv + 10.0 - 10.0 * k);
  fill_zone_cells(map, z);
  return z;
}

void fill_zone_cells(const LakeMap& map, ActionZones& z) {
  const int n = map.num_water();
  const auto& cells = map.water_cells();
  for (int c : z.centre)
    if (c < 0 || c >= n)
      throw std::invalid_argument("action zones: centre " + std::to_string(c) + " is not a water index (0.." +
                                  std::to_string(n - 1) + ")");
  const double r2 = z.radius * z.radius;
  z.zone_of.assign(n, -1);
  z.cells.assign(z.centre.size(), {});
  for (int k = 0; k < z.size(); ++k) {
    const Cell& o = cells[z.centre[k]];
    for (int i = 0; i < n; ++i) {
      const double dx = cells[i].x - o.x, dy = cells[i].y - o.y;
      if (z.zone_of[i] < 0 && dx * dx + dy * dy <= r2) {
        z.zone_of[i] = k;
        z.cells[k].push_back(i);
      }
    }
  }
}

std::vector<int> assign_vehicles(const ActionZones& zones, const LakeMap& map,
                                 const std::vector<Vec2>& positions, bool one_per_zone) {
  const int v = static_cast<int>(positions.size());
  const int nz = zones.size();
  std::vector<int> zone_of(v, -1);
  if (nz == 0) return zone_of;
  int base = v / nz, extra = v - base * nz;
  if (one_per_zone && base >= 1) base = 1, extra = 0;  // the others stay spare (-1)
  for (int k = 0; k < nz; ++k) {
    const Vec2 centre = map.water_position(zones.centre[k]);
    for (int q = 0; q < base + (k < extra ? 1 : 0); ++q) {
      int pick = -1;
      double best = std::numeric_limits<double>::infinity();
      for (int i = 0; i < v; ++i) {
        if (zone_of[i] >= 0) continue;
        const double d = distance(positions[i], centre);
        if (d < best) best = d, pick = i;
      }
      if (pick >= 0) zone_of[pick] = k;
    }
  }
  return zone_of;
}

std::string complete_zone_plan(const LakeMap& map, int vehicles, ZonePlan& plan) {
  ActionZones& z = plan.zones;
  const std::size_t k = z.centre.size();
  if (z.peak.size() != k || z.priority.size() != k)
    return "zone plan: " + std::to_string(k) + " centres but " + std::to_string(z.peak.size()) + " peaks and " +
           std::to_string(z.priority.size()) + " priorities";
  if (!(z.radius >= 0) || !std::isfinite(z.radius)) return "zone plan: bad radius " + std::to_string(z.radius);
  if (static_cast<int>(plan.assignment.size()) != vehicles)
    return "zone plan: " + std::to_string(plan.assignment.size()) + " assignments for " + std::to_string(vehicles) +
           " vehicles";
  for (int a : plan.assignment)
    if (a < -1 || a >= static_cast<int>(k)) return "zone plan: a vehicle is assigned to zone " + std::to_string(a);
  for (int c : z.centre)
    if (c < 0 || c >= map.num_water()) return "zone plan: centre " + std::to_string(c) + " is not a water index";
  if (z.cells.size() == k && static_cast<int>(z.zone_of.size()) == map.num_water()) return "";
  fill_zone_cells(map, z);
  return "";
}

}  // namespace aquafel
