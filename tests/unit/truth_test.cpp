#include "aquafel/core/truth.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "test_maps.hpp"

namespace aquafel {
namespace {

using test::map_from;
using test::rectangle_map;

/// 12 x 8 rectangle: water in x in [2, 9], y in [1, 6], land elsewhere.
LakeMap small_lake(std::vector<NamedPoint> points = {}) {
  return map_from(
      12, 8, [](int x, int y) { return x >= 2 && x <= 9 && y >= 1 && y <= 6; }, "small",
      std::move(points));
}

TEST(ShekelTruth, SinglePeakValueMatchesHandComputedNormalisation) {
  const LakeMap map = small_lake();
  const ShekelPeak p{4.0, 3.0, 5.0};
  const GroundTruth t = shekel_truth(map, {p});
  ASSERT_EQ(t.width(), 12);
  ASSERT_EQ(t.height(), 8);
  // Raw max at the peak cell: 1/c; raw min at the farthest corner of the rectangle, (11, 7):
  // d^2 = 7^2 + 4^2 = 65.
  const double fmax = 1.0 / 5.0, fmin = 1.0 / (5.0 + 65.0);
  // Cell (6, 5): d^2 = 4 + 4 = 8.
  const double expected = (1.0 / (5.0 + 8.0) - fmin) / (fmax - fmin);
  EXPECT_NEAR(t.at({6, 5}), expected, 1e-15);
  EXPECT_DOUBLE_EQ(t.at({4, 3}), 1.0);
  EXPECT_DOUBLE_EQ(t.at({11, 7}), 0.0);
  // A land cell is evaluated as well (land included in the rectangle).
  EXPECT_NEAR(t.at({0, 0}), (1.0 / (5.0 + 16.0 + 9.0) - fmin) / (fmax - fmin), 1e-15);
}

TEST(ShekelTruth, TwoPeaksNormaliseToOneOnWaterAndZeroOverTheRectangle) {
  const LakeMap map = small_lake();
  const GroundTruth t = shekel_truth(map, {{3.0, 2.0, 4.0}, {8.0, 5.0, 9.0}});
  const auto& v = t.values();
  ASSERT_EQ(v.size(), 96u);
  EXPECT_DOUBLE_EQ(*std::min_element(v.begin(), v.end()), 0.0);
  EXPECT_DOUBLE_EQ(*std::max_element(v.begin(), v.end()), 1.0);
  const auto w = t.on_water(map);
  ASSERT_EQ(static_cast<int>(w.size()), map.num_water());
  EXPECT_DOUBLE_EQ(*std::max_element(w.begin(), w.end()), 1.0);
  EXPECT_DOUBLE_EQ(t.at({3, 2}), 1.0);  // the higher (smaller c) peak is on water
  // Water minimum: strictly above 0 (the rectangle minimum lies on land), equal to on_water min.
  const double wm = t.water_min(map);
  EXPECT_GT(wm, 0.0);
  EXPECT_DOUBLE_EQ(wm, *std::min_element(w.begin(), w.end()));
  // on_water follows the water-index order.
  for (int i = 0; i < map.num_water(); ++i) EXPECT_EQ(w[i], t.at(map.water_cells()[i]));
}

TEST(ShekelTruth, SamplesReadTheContainingCellAndZeroOutside) {
  const LakeMap map = small_lake();
  const GroundTruth t = shekel_truth(map, {{4.0, 3.0, 5.0}});
  EXPECT_EQ(t.sample({6.9, 5.1}), t.at({6, 5}));
  EXPECT_EQ(t.sample({4.0, 3.999}), t.at({4, 3}));
  EXPECT_EQ(t.sample({-0.5, 3.0}), 0.0);
  EXPECT_EQ(t.sample({12.0, 3.0}), 0.0);
  EXPECT_EQ(t.sample({3.0, 8.0}), 0.0);
}

TEST(ShekelTruth, RejectsNoPeaksAndBadGrids) {
  const LakeMap map = small_lake();
  EXPECT_THROW(shekel_truth(map, {}), std::invalid_argument);
  EXPECT_THROW(GroundTruth(3, 2, std::vector<double>(5, 0.0)), std::invalid_argument);
}

std::vector<NamedPoint> four_inlets() {
  return {{"north_west", {8.0, 8.0}},
          {"south_east", {31.0, 31.0}},
          {"north_east", {31.0, 8.0}},
          {"south_west", {8.0, 31.0}}};
}

/// 40 x 40 lake, land in the middle column band x in [18, 21] (so some inlet discs are cut).
LakeMap inlet_lake() {
  return map_from(
      40, 40, [](int x, int) { return x < 18 || x > 21; }, "inlets", four_inlets());
}

TruthGeneratorConfig gen(int vehicles, std::uint64_t seed) {
  TruthGeneratorConfig c;
  c.vehicles = vehicles;
  c.seed = seed;
  c.c_min = 120.0;
  c.c_max = 520.0;
  c.inlet_radius = 6.0;
  return c;
}

bool same(const std::vector<ShekelPeak>& a, const std::vector<ShekelPeak>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].x != b[i].x || a[i].y != b[i].y || a[i].c != b[i].c) return false;
  return true;
}

/// Index of the inlet whose disc holds the peak (-1 if none).
int inlet_of(const LakeMap& map, const ShekelPeak& p, double radius) {
  for (std::size_t i = 0; i < map.points().size(); ++i)
    if (distance(Vec2{p.x, p.y}, map.points()[i].position) <= radius) return int(i);
  return -1;
}

TEST(DriftingTruth, PeaksMoveWithTheMissionClockAtTheCompassHeading) {
  const LakeMap map = rectangle_map(40, 40);
  // 0.1 m/s towards the east for boats at 2 m/s: 0.05 cells of drift per cell travelled.
  const Vec2 v = drift_velocity(0.1, 90.0, 2.0);
  EXPECT_NEAR(v.x, 0.05, 1e-12);
  EXPECT_NEAR(v.y, 0.0, 1e-12);
  const Vec2 north = drift_velocity(0.1, 0.0, 2.0);  // north is up: y decreases
  EXPECT_NEAR(north.x, 0.0, 1e-12);
  EXPECT_NEAR(north.y, -0.05, 1e-12);
  const GroundTruth still = shekel_truth(map, {{10.0, 20.0, 20.0}});
  const GroundTruth t = shekel_truth(map, {{10.0, 20.0, 20.0}}, v);
  EXPECT_FALSE(still.drifting());
  EXPECT_TRUE(t.drifting());
  EXPECT_EQ(t.values(), still.values());  // clock 0: the static field, bit for bit
  // After 200 cells of travel the peak has moved 10 cells east: the field there is the field
  // that was 10 cells west at the start.
  const GroundTruth later = t.at_clock(200.0);
  EXPECT_DOUBLE_EQ(later.at({20, 20}), still.at({10, 20}));
  EXPECT_DOUBLE_EQ(t.sample_at({20.5, 20.5}, 200.0), later.at({20, 20}));
  EXPECT_DOUBLE_EQ(t.sample_at({20.5, 20.5}, 0.0), still.at({20, 20}));
  EXPECT_DOUBLE_EQ(t.sample_at({-1.0, 3.0}, 50.0), 0.0);  // off the rectangle
  EXPECT_THROW(drift_velocity(-1.0, 0.0, 2.0), std::invalid_argument);
  EXPECT_THROW(drift_velocity(0.1, 0.0, 0.0), std::invalid_argument);
}

TEST(TruthGenerator, IsDeterministicForASeedAndDiffersForAnother) {
  const LakeMap map = inlet_lake();
  const auto a = generate_peaks(map, gen(4, 1000001));
  const auto b = generate_peaks(map, gen(4, 1000001));
  const auto c = generate_peaks(map, gen(4, 1000002));
  EXPECT_TRUE(same(a, b));
  EXPECT_FALSE(same(a, c));
  EXPECT_EQ(shekel_truth(map, a).values(), shekel_truth(map, b).values());
}

TEST(TruthGenerator, PeaksLieOnWaterWithinAnInletRadiusWithCInRange) {
  const LakeMap map = inlet_lake();
  for (int v : {2, 3, 4, 6, 8})
    for (std::uint64_t seed = 1; seed <= 60; ++seed) {
      TruthGeneratorConfig cfg = gen(v, seed);
      cfg.c_min = 200.0;
      cfg.c_max = 230.0;
      const auto peaks = generate_peaks(map, cfg);
      for (const auto& p : peaks) {
        EXPECT_EQ(p.x, std::floor(p.x));  // peaks sit on cells
        EXPECT_EQ(p.y, std::floor(p.y));
        EXPECT_TRUE(map.is_water(Cell{int(p.x), int(p.y)})) << p.x << "," << p.y;
        EXPECT_GE(inlet_of(map, p, cfg.inlet_radius), 0) << p.x << "," << p.y;
        EXPECT_GE(p.c, 200.0);
        EXPECT_LT(p.c, 230.0);
      }
    }
}

TEST(TruthGenerator, SmallFleetsPutPeaksNearDistinctInlets) {
  const LakeMap map = inlet_lake();
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    const auto peaks = generate_peaks(map, gen(4, seed));
    std::set<int> inlets;
    for (const auto& p : peaks) inlets.insert(inlet_of(map, p, 6.0));
    EXPECT_EQ(inlets.size(), peaks.size()) << "seed " << seed;
  }
}

TEST(TruthGenerator, NumberOfPeaksFollowsTheFleetSize) {
  const LakeMap map = inlet_lake();
  for (int v : {2, 3, 4, 6, 8})
    for (bool up_to : {false, true}) {
      std::set<int> seen;
      for (std::uint64_t seed = 1; seed <= 300; ++seed) {
        TruthGeneratorConfig cfg = gen(v, seed);
        cfg.peaks_up_to_fleet_size = up_to;
        seen.insert(static_cast<int>(generate_peaks(map, cfg).size()));
      }
      const int hi = v == 2 ? 2 : (up_to ? v : v - 1);
      EXPECT_EQ(*seen.begin(), 2) << "V " << v << " up_to " << up_to;
      EXPECT_EQ(*seen.rbegin(), hi) << "V " << v << " up_to " << up_to;
      EXPECT_EQ(static_cast<int>(seen.size()), hi - 1) << "every count in [2, hi] occurs";
    }
}

TEST(TruthGenerator, NamedInletsRestrictThePeaks) {
  const LakeMap map = inlet_lake();
  TruthGeneratorConfig cfg = gen(3, 5);  // M = 2, two inlets: both used
  cfg.inlets = {"south_east", "north_west"};
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    cfg.seed = seed;
    for (const auto& p : generate_peaks(map, cfg)) {
      const int i = inlet_of(map, p, cfg.inlet_radius);
      EXPECT_TRUE(i == 0 || i == 1) << "peak near inlet " << i;
    }
  }
}

TEST(TruthGenerator, MapWithoutNamedPointsIsAClearError) {
  const LakeMap map = rectangle_map(20, 20);
  try {
    generate_peaks(map, gen(4, 1));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no named inlet"), std::string::npos) << e.what();
  }
}

TEST(TruthGenerator, UnknownInletNameAndDryInletAreErrors) {
  const LakeMap map = inlet_lake();
  TruthGeneratorConfig cfg = gen(4, 1);
  cfg.inlets = {"atlantis"};
  try {
    generate_peaks(map, cfg);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("atlantis"), std::string::npos) << e.what();
  }
  // An inlet on land with no water within the radius.
  const LakeMap dry = map_from(
      40, 40, [](int x, int) { return x < 10; }, "dry", {{"west", {5, 5}}, {"east", {35, 20}}});
  try {
    generate_peaks(dry, gen(4, 1));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("east"), std::string::npos) << e.what();
  }
  TruthGeneratorConfig bad = gen(4, 1);
  bad.c_max = bad.c_min;
  EXPECT_THROW(generate_peaks(map, bad), std::invalid_argument);
}

TEST(TruthGenerator, MoreDistinctZonesThanInletsIsAnError) {
  // One inlet, V = 4: M in {2, 3} peaks need distinct inlets (V <= 4) but only one exists.
  const LakeMap map = map_from(
      30, 30, [](int, int) { return true; }, "one_inlet", {{"only", {15.0, 15.0}}});
  EXPECT_THROW(generate_peaks(map, gen(4, 1)), std::invalid_argument);
}

}  // namespace
}  // namespace aquafel
