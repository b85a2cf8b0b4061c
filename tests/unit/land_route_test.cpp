// Straight segments against land, and vehicles that must go round an island (no sockets).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "aquafel/core/map.hpp"
#include "aquafel/core/vehicle_agent.hpp"
#include "aquafel/core/water_keeper.hpp"
#include "test_maps.hpp"

namespace aquafel {
namespace {

using test::map_from;

/// 60 x 40 lake (a land border of one cell) with a 20 x 16 island in the middle (x 20..39,
/// y 12..27) and a one-cell islet at (10, 5).
LakeMap island_lake() {
  return map_from(60, 40, [](int x, int y) {
    if (x < 1 || y < 1 || x >= 59 || y >= 39) return false;
    if (x >= 20 && x <= 39 && y >= 12 && y <= 27) return false;
    return !(x == 10 && y == 5);
  });
}

/// Independent of the traversal under test: 2000 points along the segment, each on water.
bool densely_on_water(const LakeMap& m, Vec2 a, Vec2 b) {
  for (int k = 0; k <= 2000; ++k) {
    const double t = k / 2000.0;
    if (!m.is_water(a + (b - a) * t)) return false;
  }
  return true;
}

TEST(SegmentOnWater, CrossingTheIslandOrLeavingTheGridIsLand) {
  const LakeMap m = island_lake();
  EXPECT_TRUE(segment_on_water(m, {5.5, 20.5}, {15.5, 30.5}));
  EXPECT_FALSE(segment_on_water(m, {15.5, 20.5}, {45.5, 20.5}));  // through the island
  EXPECT_FALSE(segment_on_water(m, {18.2, 11.3}, {20.4, 12.6}));  // clips its north-west corner
  EXPECT_FALSE(segment_on_water(m, {9.5, 5.5}, {11.5, 5.5}));     // over the islet
  EXPECT_FALSE(segment_on_water(m, {2.5, 2.5}, {-3.0, 2.5}));     // off the lake
  EXPECT_TRUE(segment_on_water(m, {3.5, 3.5}, {3.5, 3.5}));       // no move
}

TEST(SegmentOnWater, PassingExactlyThroughACornerTouchesNoCellBesideIt) {
  // (9.5, 4.5) -> (10.5, 5.5) ends in the islet (10, 5); (9.5, 5.5) -> (10.5, 4.5) passes through
  // the islet's top-left corner (10, 5): its interior is not crossed.
  const LakeMap m = island_lake();
  EXPECT_FALSE(segment_on_water(m, {9.5, 4.5}, {10.5, 5.5}));
  EXPECT_TRUE(segment_on_water(m, {9.5, 5.5}, {10.5, 4.5}));
  EXPECT_FALSE(segment_on_water(m, {9.6, 5.5}, {10.6, 4.5}));  // a little east: through the islet
}

TEST(SegmentOnWater, AgreesWithDenseSamplingOnRandomSegments) {
  const LakeMap m = island_lake();
  std::srand(3);
  const auto coord = [](double hi) { return hi * (std::rand() / (RAND_MAX + 1.0)); };
  int crossing = 0;
  for (int i = 0; i < 3000; ++i) {
    const Vec2 a{coord(60), coord(40)}, b = a + Vec2{coord(16) - 8, coord(16) - 8};
    const bool dense = densely_on_water(m, a, b);
    crossing += !dense;
    EXPECT_EQ(segment_on_water(m, a, b), dense) << a.x << "," << a.y << " -> " << b.x << "," << b.y;
  }
  EXPECT_GT(crossing, 100);
}

struct Still : Sensor {
  double read(Vec2) override { return 0.0; }
};

class IslandCrossing : public ::testing::TestWithParam<ProjectionMode> {};

/// Every track point and every segment between two of them on water (densely_on_water).
void expect_track_on_water(const LakeMap& m, const std::vector<Vec2>& t, const std::string& who) {
  for (std::size_t i = 0; i < t.size(); ++i) {
    ASSERT_TRUE(m.is_water(t[i])) << who << " point " << i << " at " << t[i].x << "," << t[i].y;
    if (i) {
      ASSERT_TRUE(densely_on_water(m, t[i - 1], t[i]))
          << who << " segment " << i << ": " << t[i - 1].x << "," << t[i - 1].y << " -> " << t[i].x
          << "," << t[i].y;
    }
  }
}

/// One vehicle on island_lake() with the test's projection mode, stepped with fixed guidance.
class IslandDrive {
 public:
  explicit IslandDrive(ProjectionMode mode) : keeper_(map_, [&] {
    ProjectionConfig pc;
    pc.mode = mode;
    return pc;
  }()) {
    config_.budget = 1e9;
  }
  const LakeMap& map() const { return map_; }
  VehicleConfig& config() { return config_; }
  /// The track of `ticks` steps from `start`; `nearest` (optional) = closest approach to `goal`.
  std::vector<Vec2> drive(Vec2 start, std::uint64_t seed, const Guidance& g, int ticks,
                          Vec2 goal = {}, double* nearest = nullptr) {
    VehicleAgent v(0, start, keeper_, config_, seed, sensor_);
    for (int tick = 1; tick <= ticks; ++tick) {
      v.step(g, tick);
      if (nearest) *nearest = std::min(*nearest, distance(v.state().position, goal));
    }
    return v.track();
  }

 private:
  LakeMap map_ = island_lake();
  WaterKeeper keeper_;
  Still sensor_;
  VehicleConfig config_;
};

/// Every swarm target at `goal`.
Guidance pull_to(Vec2 goal) {
  Guidance g;
  g.coeff = {0.0, 2.0, 2.0, 2.0};
  g.inertia = 0.5;
  g.gbest = g.max_uncertainty = g.max_mean = goal;
  return g;
}

// No swarm pull (c = 0, inertia 1): each vehicle keeps its initial velocity, south-east at a
// seeded angle, from north-west of the island onto it. Its steps end on land; the projection
// (row shift: along the row, often to the island's far side) must not carry it across.
TEST_P(IslandCrossing, AVehicleDriftingOntoTheIslandNeverCrossesIt) {
  IslandDrive d(GetParam());
  Guidance g;
  g.coeff = {0.0, 0.0, 0.0, 0.0};
  for (std::uint64_t seed = 1; seed <= 40; ++seed)
    expect_track_on_water(d.map(), d.drive({14.5, 6.5}, seed, g, 40), "seed " + std::to_string(seed));
}

// Every swarm target on the far side: the step points straight across the island.
TEST_P(IslandCrossing, AVehicleGuidedToTheFarSideNeverCrossesTheIsland) {
  IslandDrive d(GetParam());
  for (const Vec2 start : {Vec2{10.5, 19.5}, Vec2{12.5, 9.5}, Vec2{15.5, 30.5}})
    expect_track_on_water(d.map(), d.drive(start, 11, pull_to({50.5, 20.5}), 300),
                          "from " + std::to_string(start.x));
}

// With route_round_islands (the improved profile) the same pull is followed round the island.
TEST_P(IslandCrossing, WithRouteRoundIslandsAVehicleGuidedToTheFarSideGetsThere) {
  IslandDrive d(GetParam());
  d.config().route_round_islands = true;
  const Vec2 goal{50.5, 20.5};
  double nearest = 1e9;
  const auto track = d.drive({10.5, 19.5}, 11, pull_to(goal), 100, goal, &nearest);
  expect_track_on_water(d.map(), track, "route");
  EXPECT_LT(nearest, 4.0) << "it ends at " << track.back().x << "," << track.back().y;
}

TEST(Islands, LandEnclosedByWaterIsAnIslandAndTheShoreIsNot) {
  const LakeMap m = island_lake();
  const WaterKeeper keeper(m, ProjectionConfig{});
  EXPECT_TRUE(keeper.is_island({30, 20}));
  EXPECT_TRUE(keeper.is_island({10, 5}));
  EXPECT_FALSE(keeper.is_island({0, 0}));
  EXPECT_FALSE(keeper.is_island({5, 5}));  // water
  EXPECT_TRUE(keeper.crosses_island({15.5, 20.5}, {45.5, 20.5}));
  EXPECT_FALSE(keeper.crosses_island({2.5, 2.5}, {-3.0, 2.5}));  // off the lake: shore, not island
}

INSTANTIATE_TEST_SUITE_P(Modes, IslandCrossing,
                         ::testing::Values(ProjectionMode::kRowShift, ProjectionMode::kNearestSafe));

TEST(AroundLand, ASafeStraightStepIsKeptAndAnUnreachableTargetKeepsThePosition) {
  const LakeMap m = island_lake();
  const WaterKeeper keeper(m, ProjectionConfig{});
  EXPECT_EQ(keeper.around_land({5.5, 20.5}, {8.5, 22.5}), (Vec2{8.5, 22.5}));
  const Vec2 from{15.5, 20.5}, to{44.5, 20.5};
  const Vec2 p = keeper.around_land(from, to);
  EXPECT_TRUE(densely_on_water(m, from, p));
  EXPECT_LE(distance(from, p), distance(from, to) + 1e-12);
  EXPECT_GT(distance(from, p), 0.5);
  // Two lakes with land between them: no route, the vehicle stays.
  const LakeMap two = map_from(30, 12, [](int x, int y) {
    return x >= 1 && x < 29 && y >= 1 && y < 11 && x != 15;
  });
  const WaterKeeper k2(two, ProjectionConfig{});
  EXPECT_EQ(k2.around_land({8.5, 5.5}, {22.5, 5.5}), (Vec2{8.5, 5.5}));
}

}  // namespace
}  // namespace aquafel
