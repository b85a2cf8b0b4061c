// Every planner on the bundled island lake (Chiemsee): whole in-process runs, short distances;
// every track point and every segment between two points stays on water.
#include <gtest/gtest.h>

#include <string>

#include "aquafel/core/mission.hpp"
#include "aquafel/core/simulator.hpp"
#include "aquafel/core/truth.hpp"
#include "aquafel/io/geojson.hpp"

namespace aquafel {
namespace {

const std::string kChiemsee = std::string(AQUAFEL_SOURCE_DIR) + "/scenarios/maps/chiemsee.geojson";

struct IslandLake {
  LakeMap map = io::load_lake_geojson(kChiemsee, 100.0);
  GroundTruth truth = shekel_truth(map, generate_peaks(map, [] {
                                     TruthGeneratorConfig g;
                                     g.seed = 1000001;
                                     return g;
                                   }()));
};
const IslandLake& lake() {
  static const IslandLake l;
  return l;
}

/// Independent of the core's traversal: 200 points along the segment, each on water.
bool densely_on_water(const LakeMap& m, Vec2 a, Vec2 b) {
  for (int k = 0; k <= 200; ++k)
    if (!m.is_water(a + (b - a) * (k / 200.0))) return false;
  return true;
}

TEST(IslandLake, TheIslandsAreLandCellsInsideTheWater) {
  const LakeMap& m = lake().map;
  // Herreninsel's middle and Fraueninsel (chiemsee.geojson's holes), in cells from the outline's
  // west / north edges; both are land with water on every side.
  int land_inside = 0;
  for (int y = 1; y + 1 < m.height(); ++y)
    for (int x = 1; x + 1 < m.width(); ++x) {
      const Cell c{x, y};
      if (m.is_water(c)) continue;
      bool w = false, e = false, n = false, s = false;
      for (int k = x - 1; k >= 0 && !w; --k) w = m.is_water(Cell{k, y});
      for (int k = x + 1; k < m.width() && !e; ++k) e = m.is_water(Cell{k, y});
      for (int k = y - 1; k >= 0 && !n; --k) n = m.is_water(Cell{x, k});
      for (int k = y + 1; k < m.height() && !s; ++k) s = m.is_water(Cell{x, k});
      land_inside += w && e && n && s;
    }
  EXPECT_GT(land_inside, 200);  // Herreninsel alone is about 2.4 km^2
  EXPECT_GT(m.num_water(), 7000);
  EXPECT_LT(m.num_water(), 8500);
}

class IslandLakeRun : public ::testing::TestWithParam<std::pair<Planner, Profile>> {};

TEST_P(IslandLakeRun, EveryTrackStaysOnWater) {
  const auto [planner, profile] = GetParam();
  const LakeMap& m = lake().map;
  MissionConfig c = make_mission(planner, profile, 4, m.height());
  c.total_distance = 200.0;
  if (c.two_phase()) c.exploration_distance = 100.0;
  c.seed = 1000001;
  const RunResult r = simulate(m, lake().truth, c);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  for (std::size_t v = 0; v < r.tracks.size(); ++v) {
    const auto& t = r.tracks[v];
    for (std::size_t i = 0; i < t.size(); ++i) {
      ASSERT_TRUE(m.is_water(t[i])) << "vehicle " << v << " point " << i;
      if (i) {
        ASSERT_TRUE(densely_on_water(m, t[i - 1], t[i]))
            << "vehicle " << v << " segment " << i << ": " << t[i - 1].x << "," << t[i - 1].y
            << " -> " << t[i].x << "," << t[i].y;
      }
    }
  }
}

std::vector<std::pair<Planner, Profile>> cases() {
  std::vector<std::pair<Planner, Profile>> out;
  for (Profile pr : {Profile::kReference, Profile::kImproved})
    for (Planner p : all_planners()) out.push_back({p, pr});
  return out;
}
INSTANTIATE_TEST_SUITE_P(AllPlanners, IslandLakeRun, ::testing::ValuesIn(cases()),
                         [](const auto& i) {
                           return std::string(to_string(i.param.first)) + "_" +
                                  to_string(i.param.second);
                         });

}  // namespace
}  // namespace aquafel
