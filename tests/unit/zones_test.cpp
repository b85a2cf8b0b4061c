#include "aquafel/core/zones.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "test_maps.hpp"

namespace aquafel {
namespace {

using test::bump;
using test::field_on_water;
using test::rectangle_map;

int windex(const LakeMap& m, int x, int y) { return m.water_index(Cell{x, y}); }

/// Water cells within `r` (<=) of cell `c`, brute force, ascending water index.
std::vector<int> disc(const LakeMap& m, Cell c, double r) {
  std::vector<int> out;
  for (int i = 0; i < m.num_water(); ++i) {
    const Cell w = m.water_cells()[i];
    const double dx = w.x - c.x, dy = w.y - c.y;
    if (dx * dx + dy * dy <= r * r) out.push_back(i);
  }
  return out;
}

/// Structural invariants of any zone set.
void check_partition(const LakeMap& m, const ActionZones& z) {
  ASSERT_EQ(static_cast<int>(z.zone_of.size()), m.num_water());
  ASSERT_EQ(z.cells.size(), z.centre.size());
  ASSERT_EQ(z.peak.size(), z.centre.size());
  ASSERT_EQ(z.priority.size(), z.centre.size());
  std::vector<int> count(m.num_water(), 0);
  for (int k = 0; k < z.size(); ++k) {
    EXPECT_TRUE(std::is_sorted(z.cells[k].begin(), z.cells[k].end()));
    for (int i : z.cells[k]) {
      ++count[i];
      EXPECT_EQ(z.zone_of[i], k);
    }
    EXPECT_EQ(z.zone_of[z.centre[k]], k) << "a zone holds its own centre";
  }
  for (int i = 0; i < m.num_water(); ++i) {
    EXPECT_LE(count[i], 1) << "cell " << i << " in two zones";
    if (count[i] == 0) {
      EXPECT_EQ(z.zone_of[i], -1);
    }
  }
}

TEST(ActionZones, TwoBumpsGiveTwoZonesAtThePeaksWithFullDiscs) {
  const LakeMap m = rectangle_map(30, 20);
  const Cell a{5, 5}, b{24, 14};
  const auto f = field_on_water(m, [&](Cell c) { return bump(c, a, 1.0, 2.0) + bump(c, b, 0.8, 2.0); });
  const ActionZones z = compute_action_zones(m, f, 4, 6.0, 0.33);
  check_partition(m, z);
  ASSERT_EQ(z.size(), 2);
  EXPECT_EQ(z.centre[0], windex(m, 5, 5));
  EXPECT_EQ(z.centre[1], windex(m, 24, 14));
  EXPECT_DOUBLE_EQ(z.peak[0], f[windex(m, 5, 5)]);
  EXPECT_DOUBLE_EQ(z.peak[1], f[windex(m, 24, 14)]);
  EXPECT_DOUBLE_EQ(z.radius, 6.0);
  EXPECT_EQ(z.cells[0], disc(m, a, 6.0));
  EXPECT_EQ(z.cells[1], disc(m, b, 6.0));
  // Priority: 10 * max_zones + 10, minus 10 per zone.
  EXPECT_DOUBLE_EQ(z.priority[0], 50.0);
  EXPECT_DOUBLE_EQ(z.priority[1], 40.0);
}

TEST(ActionZones, DiscsAreClippedByTheShoreline) {
  const LakeMap m = test::l_shape_map(30, 20);  // land border of one cell
  const Cell a{3, 3};
  const auto f = field_on_water(m, [&](Cell c) { return bump(c, a, 1.0, 1.5); });
  const ActionZones z = compute_action_zones(m, f, 2, 5.0, 0.33);
  check_partition(m, z);
  ASSERT_EQ(z.size(), 1);
  EXPECT_EQ(z.centre[0], windex(m, 3, 3));
  EXPECT_EQ(z.cells[0], disc(m, a, 5.0));
  EXPECT_LT(z.cells[0].size(), 81u);  // a full disc of radius 5 has 81 cells
  for (int i : z.cells[0]) EXPECT_TRUE(m.is_water(m.water_cells()[i]));
}

TEST(ActionZones, CandidatesWithinTheRadiusOfACentreAreDropped) {
  const LakeMap m = rectangle_map(30, 20);
  // Two narrow spikes 4 cells apart.
  auto f = field_on_water(m, [](Cell) { return 0.0; });
  f[windex(m, 10, 10)] = 1.0;
  f[windex(m, 14, 10)] = 0.9;
  const ActionZones wide = compute_action_zones(m, f, 4, 4.0, 0.33);  // distance 4 <= radius
  ASSERT_EQ(wide.size(), 1);
  EXPECT_EQ(wide.centre[0], windex(m, 10, 10));
  const ActionZones narrow = compute_action_zones(m, f, 4, 3.9, 0.33);
  check_partition(m, narrow);
  ASSERT_EQ(narrow.size(), 2);
  EXPECT_EQ(narrow.centre[0], windex(m, 10, 10));
  EXPECT_EQ(narrow.centre[1], windex(m, 14, 10));
}

TEST(ActionZones, CandidatesBelowTheThresholdNeverBecomeCentres) {
  const LakeMap m = rectangle_map(30, 20);
  auto f = field_on_water(m, [](Cell) { return 0.0; });
  f[windex(m, 3, 3)] = 1.0;
  f[windex(m, 20, 15)] = 0.32;  // below 0.33 * max
  f[windex(m, 27, 2)] = 0.33;   // exactly at the threshold: a candidate (>=)
  const ActionZones z = compute_action_zones(m, f, 4, 5.0, 0.33);
  ASSERT_EQ(z.size(), 2);
  EXPECT_EQ(z.centre[0], windex(m, 3, 3));
  EXPECT_EQ(z.centre[1], windex(m, 27, 2));
  // The sub-threshold cell is still taken into a zone if within a radius (it is not here).
  EXPECT_EQ(z.zone_of[windex(m, 20, 15)], -1);
}

TEST(ActionZones, EarlierZonesWinOverlaps) {
  const LakeMap m = rectangle_map(30, 20);
  auto f = field_on_water(m, [](Cell) { return 0.0; });
  const Cell a{10, 10}, b{16, 10};  // 6 apart, radius 5: the discs overlap
  f[windex(m, a.x, a.y)] = 0.9;
  f[windex(m, b.x, b.y)] = 1.0;  // higher: zone 0
  const ActionZones z = compute_action_zones(m, f, 3, 5.0, 0.33);
  check_partition(m, z);
  ASSERT_EQ(z.size(), 2);
  EXPECT_EQ(z.centre[0], windex(m, b.x, b.y));
  EXPECT_EQ(z.centre[1], windex(m, a.x, a.y));
  EXPECT_EQ(z.cells[0], disc(m, b, 5.0));
  std::vector<int> expected1;
  const auto da = disc(m, a, 5.0), db = disc(m, b, 5.0);
  std::set_difference(da.begin(), da.end(), db.begin(), db.end(), std::back_inserter(expected1));
  EXPECT_EQ(z.cells[1], expected1);
  EXPECT_LT(z.cells[1].size(), da.size());
  EXPECT_EQ(z.zone_of[windex(m, 13, 10)], 0);  // in both discs
}

TEST(ActionZones, AtMostMaxZonesInDescendingPeakOrder) {
  const LakeMap m = rectangle_map(30, 20);
  auto f = field_on_water(m, [](Cell) { return 0.0; });
  const std::vector<std::pair<Cell, double>> spikes{
      {{2, 2}, 0.6}, {{27, 2}, 0.9}, {{2, 17}, 1.0}, {{27, 17}, 0.7}, {{15, 10}, 0.8}};
  for (const auto& s : spikes) f[windex(m, s.first.x, s.first.y)] = s.second;
  const ActionZones z = compute_action_zones(m, f, 3, 4.0, 0.33);
  check_partition(m, z);
  ASSERT_EQ(z.size(), 3);
  EXPECT_EQ(z.centre[0], windex(m, 2, 17));
  EXPECT_EQ(z.centre[1], windex(m, 27, 2));
  EXPECT_EQ(z.centre[2], windex(m, 15, 10));
  EXPECT_DOUBLE_EQ(z.priority[0], 40.0);
  EXPECT_DOUBLE_EQ(z.priority[2], 20.0);
  EXPECT_EQ(z.zone_of[windex(m, 27, 17)], -1);
  const ActionZones all = compute_action_zones(m, f, 10, 4.0, 0.33);
  EXPECT_EQ(all.size(), 5);
}

TEST(ActionZones, TiesGoToTheFirstWaterIndex) {
  const LakeMap m = rectangle_map(30, 20);
  auto f = field_on_water(m, [](Cell) { return 0.0; });
  f[windex(m, 25, 3)] = 1.0;
  f[windex(m, 4, 12)] = 1.0;  // later in y-major order
  const ActionZones z = compute_action_zones(m, f, 1, 3.0, 0.33);
  ASSERT_EQ(z.size(), 1);
  EXPECT_EQ(z.centre[0], windex(m, 25, 3));
}

TEST(ActionZones, FieldOfWrongSizeIsRejected) {
  const LakeMap m = rectangle_map(5, 5);
  EXPECT_THROW(compute_action_zones(m, std::vector<double>(24, 0.0), 2, 2.0, 0.33),
               std::invalid_argument);
}

TEST(ZoneConfig, RadiusIsLengthOverFleetSize) {
  ZoneConfig c;
  c.length_cells = 100.0;
  EXPECT_DOUBLE_EQ(c.radius(4), 25.0);
  EXPECT_DOUBLE_EQ(c.radius(6), 100.0 / 6.0);
  EXPECT_TRUE(c.validate().empty());
  c.threshold_fraction = 1.5;
  EXPECT_FALSE(c.validate().empty());
}

/// Three spike zones on a 30 x 20 lake: centres (3, 3) > (26, 3) > (15, 16).
ActionZones three_zones(const LakeMap& m) {
  auto f = field_on_water(m, [](Cell) { return 0.0; });
  f[windex(m, 3, 3)] = 1.0;
  f[windex(m, 26, 3)] = 0.9;
  f[windex(m, 15, 16)] = 0.8;
  ActionZones z = compute_action_zones(m, f, 4, 4.0, 0.33);
  EXPECT_EQ(z.size(), 3);
  return z;
}

TEST(AssignVehicles, FourVehiclesThreeZonesGetQuotasTwoOneOne) {
  const LakeMap m = rectangle_map(30, 20);
  const ActionZones z = three_zones(m);
  ASSERT_EQ(z.size(), 3);
  // Vehicle 0 near zone 2, vehicle 1 near zone 0, 2 near zone 1, 3 in the middle (closest to
  // zone 0 after vehicle 1: zone 0 takes it as its second member).
  const std::vector<Vec2> pos{{15, 14}, {4, 4}, {25, 4}, {12, 6}};
  const auto a = assign_vehicles(z, m, pos);
  ASSERT_EQ(a.size(), 4u);
  EXPECT_EQ(a, (std::vector<int>{2, 0, 1, 0}));
  std::vector<int> count(3, 0);
  for (int k : a) ++count.at(k);
  EXPECT_EQ(count, (std::vector<int>{2, 1, 1}));
}

TEST(AssignVehicles, ZonesInOrderPickTheNearestUnassignedVehicle) {
  const LakeMap m = rectangle_map(30, 20);
  const ActionZones z = three_zones(m);
  // Every vehicle is nearest to zone 1's centre; zone 0 still chooses first and takes the one
  // nearest to its own centre, greedily.
  const std::vector<Vec2> pos{{24, 3}, {20, 3}, {25, 5}, {27, 8}};
  const auto a = assign_vehicles(z, m, pos);
  // Zone 0 (3,3): nearest two are vehicle 1 (17) and vehicle 0 (21). Zone 1 (26,3): of {2, 3},
  // vehicle 2 (2.24). Zone 2 gets vehicle 3.
  EXPECT_EQ(a, (std::vector<int>{0, 0, 1, 2}));
}

TEST(AssignVehicles, TwoVehiclesTwoZonesOneEach) {
  const LakeMap m = rectangle_map(30, 20);
  auto f = field_on_water(m, [](Cell) { return 0.0; });
  f[windex(m, 3, 3)] = 1.0;
  f[windex(m, 26, 16)] = 0.5;
  const ActionZones z = compute_action_zones(m, f, 2, 5.0, 0.33);
  ASSERT_EQ(z.size(), 2);
  EXPECT_EQ(assign_vehicles(z, m, {{25, 15}, {4, 2}}), (std::vector<int>{1, 0}));
  EXPECT_EQ(assign_vehicles(z, m, {{4, 2}, {25, 15}}), (std::vector<int>{0, 1}));
}

TEST(AssignVehicles, EveryVehicleIsAssignedAndTiesGoToTheFirstVehicle) {
  const LakeMap m = rectangle_map(30, 20);
  auto f = field_on_water(m, [](Cell) { return 0.0; });
  f[windex(m, 10, 10)] = 1.0;
  const ActionZones one = compute_action_zones(m, f, 3, 5.0, 0.33);
  ASSERT_EQ(one.size(), 1);
  EXPECT_EQ(assign_vehicles(one, m, {{1, 1}, {20, 18}, {9, 9}}), (std::vector<int>{0, 0, 0}));
  // One per zone (spare_vehicles_explore): the nearest takes the zone, the others are spare.
  EXPECT_EQ(assign_vehicles(one, m, {{1, 1}, {20, 18}, {9, 9}}, true), (std::vector<int>{-1, -1, 0}));
  const ActionZones z = three_zones(m);
  // Vehicles 0 and 1 equidistant from zone 0's centre (3,3): vehicle 0 first.
  const auto a = assign_vehicles(z, m, {{3, 7}, {7, 3}, {10, 19}});
  EXPECT_EQ(a, (std::vector<int>{0, 1, 2}));
  // More zones than vehicles: the highest-priority zones get one each.
  EXPECT_EQ(assign_vehicles(z, m, {{15, 15}, {3, 4}}), (std::vector<int>{1, 0}));
  for (int v = 1; v <= 7; ++v) {
    std::vector<Vec2> pos;
    for (int i = 0; i < v; ++i) pos.push_back({double(3 * i % 29), double(7 * i % 19)});
    const auto as = assign_vehicles(z, m, pos);
    for (int k : as) EXPECT_GE(k, 0) << v << " vehicles";
  }
}

TEST(AssignVehicles, NoZonesLeavesVehiclesUnassigned) {
  const LakeMap m = rectangle_map(10, 10);
  ActionZones none;
  none.zone_of.assign(m.num_water(), -1);
  EXPECT_EQ(assign_vehicles(none, m, {{1, 1}, {2, 2}}), (std::vector<int>{-1, -1}));
}

}  // namespace
}  // namespace aquafel
