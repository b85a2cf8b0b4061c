#include "aquafel/core/water_keeper.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "test_maps.hpp"

namespace aquafel {
namespace {

using test::map_from;
using test::rectangle_map;

ProjectionConfig cfg(ProjectionMode mode, int margin, int inset) {
  ProjectionConfig c;
  c.mode = mode;
  c.margin = margin;
  c.inset = inset;
  return c;
}

/// Ellipse with an island and a narrow bay: rows with several safe runs and rows with none.
LakeMap tricky_lake() {
  return map_from(60, 40, [](int x, int y) {
    const double u = (x + 0.5 - 30.0) / 28.0, v = (y + 0.5 - 20.0) / 18.0;
    if (u * u + v * v > 1.0) return false;
    if (std::abs(x - 30) <= 4 && std::abs(y - 20) <= 3) return false;  // island
    if (x >= 44 && x <= 50 && y >= 4 && y <= 12 && x != 47) return false;  // land with a 1-cell canal
    return true;
  });
}

double unit(std::mt19937_64& rng) { return double(rng() >> 11) * (1.0 / 9007199254740992.0); }

/// A few thousand positions: inside, around and far outside the rectangle, plus non-finite ones.
std::vector<Vec2> probe_positions(const LakeMap& m, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Vec2> out;
  for (int i = 0; i < 3000; ++i)
    out.push_back({-10.0 + unit(rng) * (m.width() + 20.0), -10.0 + unit(rng) * (m.height() + 20.0)});
  for (int i = 0; i < 200; ++i)
    out.push_back({(unit(rng) - 0.5) * 2e6, (unit(rng) - 0.5) * 2e6});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (Vec2 p : {Vec2{nan, 5.0}, Vec2{5.0, nan}, Vec2{nan, nan}, Vec2{inf, 3.0}, Vec2{-inf, -inf},
                 Vec2{1e300, -1e300}, Vec2{0.0, 0.0}, Vec2{double(m.width()), double(m.height())},
                 Vec2{-0.0, 1e-300}})
    out.push_back(p);
  return out;
}

class ProjectionAllModes : public ::testing::TestWithParam<ProjectionConfig> {};

TEST_P(ProjectionAllModes, EveryPositionProjectsToASafeWaterCell) {
  for (const LakeMap& m : {tricky_lake(), test::l_shape_map(40, 30), test::ellipse_map(31, 47)}) {
    const WaterKeeper k(m, GetParam());
    ASSERT_GT(k.num_safe(), 0);
    for (Vec2 p : probe_positions(m, 42)) {
      const Projection pr = k.project(p);
      ASSERT_TRUE(std::isfinite(pr.position.x) && std::isfinite(pr.position.y)) << p.x << "," << p.y;
      ASSERT_TRUE(k.is_safe(pr.position)) << "from " << p.x << "," << p.y << " to "
                                          << pr.position.x << "," << pr.position.y;
      ASSERT_TRUE(m.is_water(pr.position)) << p.x << "," << p.y;
      EXPECT_EQ(pr.moved, !k.is_safe(p) || !std::isfinite(p.x) || !std::isfinite(p.y));
    }
  }
}

TEST_P(ProjectionAllModes, SafePositionsAreUnchanged) {
  const LakeMap m = tricky_lake();
  const WaterKeeper k(m, GetParam());
  int safe = 0;
  for (Vec2 p : probe_positions(m, 7)) {
    if (!k.is_safe(p)) continue;
    ++safe;
    const Projection pr = k.project(p);
    EXPECT_FALSE(pr.moved);
    EXPECT_EQ(pr.position.x, p.x);
    EXPECT_EQ(pr.position.y, p.y);
  }
  EXPECT_GT(safe, 500);
}

TEST_P(ProjectionAllModes, SafeCellsAreWaterAndNotOnTheShore) {
  const LakeMap m = tricky_lake();
  const ProjectionConfig c = GetParam();
  const WaterKeeper k(m, c);
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) {
      if (!k.is_safe(Cell{x, y})) continue;
      EXPECT_TRUE(m.is_water(Cell{x, y}));
      // Both modes keep `margin` water cells on either side along the row.
      for (int d = -c.margin; d <= c.margin; ++d) EXPECT_TRUE(m.is_water(Cell{x + d, y}));
    }
  EXPECT_FALSE(k.is_safe(Cell{-1, 5}));
  EXPECT_FALSE(k.is_safe(Cell{5, m.height()}));
}

INSTANTIATE_TEST_SUITE_P(
    Modes, ProjectionAllModes,
    ::testing::Values(cfg(ProjectionMode::kRowShift, 2, 2), cfg(ProjectionMode::kRowShift, 1, 0),
                      cfg(ProjectionMode::kNearestSafe, 2, 0),
                      cfg(ProjectionMode::kNearestSafe, 1, 0)));

TEST(WaterKeeper, SafeAreaOfARectangleIsTheErodedRectangle) {
  const LakeMap m = rectangle_map(20, 10);
  for (ProjectionMode mode : {ProjectionMode::kRowShift, ProjectionMode::kNearestSafe}) {
    const WaterKeeper k(m, cfg(mode, 2, 2));
    EXPECT_EQ(k.num_safe(), 16 * 6);
    EXPECT_TRUE(k.is_safe(Cell{2, 2}));
    EXPECT_TRUE(k.is_safe(Cell{17, 7}));
    EXPECT_FALSE(k.is_safe(Cell{1, 4}));
    EXPECT_FALSE(k.is_safe(Cell{18, 4}));
    EXPECT_FALSE(k.is_safe(Cell{5, 1}));
    EXPECT_FALSE(k.is_safe(Cell{5, 8}));
  }
}

TEST(WaterKeeper, RowShiftMovesAlongTheRowToInsetInsideTheSafeRun) {
  const LakeMap m = rectangle_map(20, 10);  // safe run of every band row: x in [2, 17]
  const WaterKeeper k(m, cfg(ProjectionMode::kRowShift, 2, 2));
  Projection p = k.project({0.5, 4.3});
  EXPECT_TRUE(p.moved);
  EXPECT_EQ(p.position.x, 4.0);
  EXPECT_EQ(p.position.y, 4.3);
  p = k.project({19.2, 4.3});
  EXPECT_EQ(p.position.x, 15.0);
  EXPECT_EQ(p.position.y, 4.3);
  // Rows outside the safe band (y in [2, 7]) first move `inset` rows inside it; then, as in the
  // authors' code (REFERENCE 1.3), x goes to the run's edge + inset even if it was inside the run.
  p = k.project({10.5, 0.4});
  EXPECT_EQ(p.position.x, 15.0);
  EXPECT_EQ(p.position.y, 4.0);
  p = k.project({10.5, 9.7});
  EXPECT_EQ(p.position.x, 15.0);
  EXPECT_EQ(p.position.y, 5.0);
  p = k.project({1.5, 0.4});
  EXPECT_EQ(p.position.x, 4.0);
  EXPECT_EQ(p.position.y, 4.0);
  // Corner: both.
  p = k.project({0.2, 9.9});
  EXPECT_EQ(p.position.x, 4.0);
  EXPECT_EQ(p.position.y, 5.0);
}

TEST(WaterKeeper, RowShiftKeepsYWhenTheRowHasASafeRun) {
  const LakeMap m = tricky_lake();
  const WaterKeeper k(m, cfg(ProjectionMode::kRowShift, 2, 2));
  int checked = 0;
  for (Vec2 p : probe_positions(m, 3)) {
    if (!(p.x >= 0 && p.y >= 0 && p.x < m.width() && p.y < m.height()) || k.is_safe(p)) continue;
    const int y = cell_of(p).y;
    bool row_has_safe = false;
    for (int x = 0; x < m.width(); ++x) row_has_safe |= k.is_safe(Cell{x, y});
    if (!row_has_safe) continue;
    const Projection pr = k.project(p);
    EXPECT_EQ(pr.position.y, p.y) << p.x << "," << p.y;
    ++checked;
  }
  EXPECT_GT(checked, 300);
}

TEST(WaterKeeper, RowShiftPicksTheNearestRunOfTheRow) {
  const LakeMap m = tricky_lake();
  const WaterKeeper k(m, cfg(ProjectionMode::kRowShift, 2, 2));
  // Row 20 crosses the island (x in [26, 34] is land): runs end at x = 23 and start at x = 37.
  ASSERT_TRUE(k.is_safe(Cell{23, 20}));
  ASSERT_FALSE(k.is_safe(Cell{24, 20}));
  ASSERT_FALSE(k.is_safe(Cell{36, 20}));
  ASSERT_TRUE(k.is_safe(Cell{37, 20}));
  EXPECT_EQ(k.project({28.5, 20.5}).position.x, 21.0);  // nearer to the western run's end 24
  EXPECT_EQ(k.project({32.5, 20.5}).position.x, 39.0);  // nearer to the eastern run's start 37
}

TEST(WaterKeeper, NearestSafeGoesToTheNearestSafeCellCentre) {
  const LakeMap m = tricky_lake();
  const WaterKeeper k(m, cfg(ProjectionMode::kNearestSafe, 2, 0));
  std::vector<Vec2> centres;
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x)
      if (k.is_safe(Cell{x, y})) centres.push_back(centre_of(Cell{x, y}));
  int checked = 0;
  for (Vec2 p : probe_positions(m, 11)) {
    if (!(p.x >= 0 && p.y >= 0 && p.x < m.width() && p.y < m.height()) || k.is_safe(p)) continue;
    double best = 1e300;
    for (Vec2 c : centres) best = std::min(best, distance(c, p));
    const Projection pr = k.project(p);
    EXPECT_NEAR(distance(pr.position, p), best, 1e-12) << p.x << "," << p.y;
    const Cell pc = cell_of(pr.position);
    EXPECT_EQ(pr.position.x, pc.x + 0.5);
    EXPECT_EQ(pr.position.y, pc.y + 0.5);
    ++checked;
  }
  EXPECT_GT(checked, 300);
  EXPECT_EQ(k.nearest_safe({30.5, 20.5}).x, k.project({30.5, 20.5}).position.x);
}

TEST(WaterKeeper, NearestSafeReflectsTheOutwardVelocityComponent) {
  const LakeMap m = rectangle_map(20, 10);
  const WaterKeeper k(m, cfg(ProjectionMode::kNearestSafe, 2, 0));
  const Vec2 attempted{19.3, 5.5};
  const Projection pr = k.project(attempted);
  ASSERT_TRUE(pr.moved);
  EXPECT_EQ(pr.position.x, 17.5);
  EXPECT_EQ(pr.position.y, 5.5);
  // Outward normal is +x: the x component is reflected, y kept.
  const Vec2 v = k.velocity_after({2.0, -1.5}, attempted, pr.position);
  EXPECT_DOUBLE_EQ(v.x, -2.0);
  EXPECT_DOUBLE_EQ(v.y, -1.5);
  // Already inward: unchanged.
  const Vec2 w = k.velocity_after({-1.0, 0.5}, attempted, pr.position);
  EXPECT_DOUBLE_EQ(w.x, -1.0);
  EXPECT_DOUBLE_EQ(w.y, 0.5);
  // Oblique normal: the component along n flips sign, the tangential one is kept.
  const Vec2 a{20.0, 11.0}, b{17.0, 7.0};  // n = (0.6, 0.8)
  const Vec2 u{1.0, 2.0};
  const Vec2 r = k.velocity_after(u, a, b);
  EXPECT_NEAR(r.x * 0.6 + r.y * 0.8, -(u.x * 0.6 + u.y * 0.8), 1e-12);
  EXPECT_NEAR(r.x * -0.8 + r.y * 0.6, u.x * -0.8 + u.y * 0.6, 1e-12);
  // No displacement: unchanged.
  const Vec2 z = k.velocity_after(u, b, b);
  EXPECT_EQ(z.x, u.x);
  EXPECT_EQ(z.y, u.y);
}

TEST(WaterKeeper, RowShiftLeavesTheVelocityUnchanged) {
  const LakeMap m = rectangle_map(20, 10);
  const WaterKeeper k(m, cfg(ProjectionMode::kRowShift, 2, 2));
  const Vec2 v = k.velocity_after({2.0, -1.5}, {19.3, 5.5}, {15.0, 5.5});
  EXPECT_EQ(v.x, 2.0);
  EXPECT_EQ(v.y, -1.5);
}

TEST(WaterKeeper, MapWithoutSafeCellsOrNegativeMarginIsRejected) {
  const LakeMap m = rectangle_map(4, 4);
  EXPECT_THROW(WaterKeeper(m, cfg(ProjectionMode::kRowShift, 2, 2)), std::invalid_argument);
  EXPECT_THROW(WaterKeeper(m, cfg(ProjectionMode::kNearestSafe, 2, 0)), std::invalid_argument);
  EXPECT_THROW(WaterKeeper(m, cfg(ProjectionMode::kRowShift, -1, 0)), std::invalid_argument);
  EXPECT_NO_THROW(WaterKeeper(m, cfg(ProjectionMode::kNearestSafe, 1, 0)));
}

}  // namespace
}  // namespace aquafel
