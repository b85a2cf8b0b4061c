#include "aquafel/core/polygon.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

namespace aquafel {
namespace {

Polygon square(double x0, double y0, double side) {
  return {{{x0, y0}, {x0 + side, y0}, {x0 + side, y0 + side}, {x0, y0 + side}}, {}};
}

/// L-shape in a 1 km box: the full southern half plus the western half of the northern half.
Polygon l_shape() {
  return {{{0, 0}, {1000, 0}, {1000, 500}, {500, 500}, {500, 1000}, {0, 1000}}, {}};
}

RasterSpec spec(double cell, double margin) {
  RasterSpec s;
  s.cell_size_m = cell;
  s.margin_m = margin;
  return s;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no std::invalid_argument thrown)";
}

TEST(PolygonRasterise, SquareFillsExactlyItsCellsWithoutMargin) {
  const LakeMap m = rasterise_lake({square(0, 0, 1000)}, spec(100, 0), "sq");
  EXPECT_EQ(m.width(), 10);
  EXPECT_EQ(m.height(), 10);
  EXPECT_EQ(m.num_water(), 100);
  EXPECT_DOUBLE_EQ(m.cell_size_m(), 100.0);
  EXPECT_EQ(m.name(), "sq");
}

TEST(PolygonRasterise, MarginAddsLandOnEverySide) {
  const LakeMap m = rasterise_lake({square(5000, -3000, 1000)}, spec(100, 200), "sq");
  EXPECT_EQ(m.width(), 14);
  EXPECT_EQ(m.height(), 14);
  EXPECT_EQ(m.num_water(), 100);
  EXPECT_EQ(m.min_water_x(), 2);
  EXPECT_EQ(m.max_water_x(), 11);
  EXPECT_EQ(m.min_water_y(), 2);
  EXPECT_EQ(m.max_water_y(), 11);
}

TEST(PolygonRasterise, SizeRoundsUpToWholeCells) {
  const LakeMap m = rasterise_lake({square(0, 0, 1050)}, spec(100, 0), "sq");
  EXPECT_EQ(m.width(), 11);
  EXPECT_EQ(m.height(), 11);
}

TEST(PolygonRasterise, LShapeCountAndRowZeroIsNorth) {
  const LakeMap m = rasterise_lake({l_shape()}, spec(100, 0), "L");
  ASSERT_EQ(m.width(), 10);
  ASSERT_EQ(m.height(), 10);
  EXPECT_EQ(m.num_water(), 75);
  // Row 0 is the northmost (y from 900 to 1000 m): only the western arm is water.
  for (int x = 0; x < 10; ++x) EXPECT_EQ(m.is_water(Cell{x, 0}), x < 5) << "x=" << x;
  // Row 9 is the southmost: the full width is water.
  for (int x = 0; x < 10; ++x) EXPECT_TRUE(m.is_water(Cell{x, 9})) << "x=" << x;
  // North-east quadrant is land, south-east is water.
  EXPECT_FALSE(m.is_water(Cell{7, 2}));
  EXPECT_TRUE(m.is_water(Cell{7, 7}));
}

TEST(PolygonRasterise, WindingOrderDoesNotMatter) {
  Polygon l = l_shape();
  std::reverse(l.outer.begin(), l.outer.end());
  EXPECT_EQ(rasterise_lake({l}, spec(100, 0), "L").num_water(), 75);
}

TEST(PolygonRasterise, ClosedRingIsAcceptedLikeAnOpenOne) {
  Polygon l = l_shape();
  l.outer.push_back(l.outer.front());
  EXPECT_EQ(rasterise_lake({l}, spec(100, 0), "L").num_water(), 75);
}

TEST(PolygonRasterise, HoleIsExcluded) {
  Polygon p = square(0, 0, 1000);
  p.holes.push_back({{400, 400}, {600, 400}, {600, 600}, {400, 600}});
  const LakeMap m = rasterise_lake({p}, spec(100, 0), "island");
  EXPECT_EQ(m.num_water(), 96);
  for (int y = 4; y <= 5; ++y)
    for (int x = 4; x <= 5; ++x) EXPECT_FALSE(m.is_water(Cell{x, y})) << x << "," << y;
  EXPECT_TRUE(m.is_water(Cell{3, 4}));
  EXPECT_TRUE(m.is_water(Cell{6, 5}));
}

TEST(PolygonRasterise, SeveralPolygonsAreUnited) {
  const LakeMap m =
      rasterise_lake({square(0, 0, 500), square(1000, 1000, 500)}, spec(100, 0), "two");
  EXPECT_EQ(m.width(), 15);
  EXPECT_EQ(m.height(), 15);
  EXPECT_EQ(m.num_water(), 50);
  EXPECT_TRUE(m.is_water(Cell{12, 2}));   // north-east square
  EXPECT_TRUE(m.is_water(Cell{2, 12}));   // south-west square
  EXPECT_FALSE(m.is_water(Cell{2, 2}));
}

TEST(PolygonRasterise, HorizontalEdgesOnCellCentreRowsAreRobust) {
  // A U in a 1 km box whose notch floor (y = 450 m) lies exactly on the centre line of row 5
  // (centres at y = 1000 - (row + 0.5) * 100). Edges are half-open in y, so a centre exactly on
  // a horizontal edge takes the side above it: row 5 belongs to the notch (land).
  const Polygon u{{{0, 0}, {1000, 0}, {1000, 1000}, {600, 1000}, {600, 450}, {400, 450},
                   {400, 1000}, {0, 1000}},
                  {}};
  const LakeMap m = rasterise_lake({u}, spec(100, 0), "U");
  // Rows 0..5: the two arms only (4 + 4 cells); rows 6..9: full width.
  EXPECT_EQ(m.num_water(), 6 * 8 + 4 * 10);
  EXPECT_FALSE(m.is_water(Cell{4, 0}));
  EXPECT_FALSE(m.is_water(Cell{5, 5}));
  EXPECT_TRUE(m.is_water(Cell{3, 5}));
  EXPECT_TRUE(m.is_water(Cell{5, 6}));
  // Points exactly on the horizontal line of the notch floor.
  EXPECT_TRUE(ring_contains(u.outer, {200, 450}));
  EXPECT_TRUE(ring_contains(u.outer, {800, 450}));
  EXPECT_FALSE(ring_contains(u.outer, {1200, 450}));
  EXPECT_FALSE(ring_contains(u.outer, {-200, 450}));
  EXPECT_FALSE(ring_contains(u.outer, {500, 700}));
  EXPECT_TRUE(ring_contains(u.outer, {500, 300}));
}

TEST(PolygonRasterise, NamedPointsConvertToCellsWithYFlipped) {
  const LakeMap m = rasterise_lake({square(0, 0, 1000)}, spec(100, 200), "sq",
                                   {{"ne", {850, 950}}, {"sw", {150, 50}}});
  ASSERT_EQ(m.points().size(), 2u);
  const NamedPoint* ne = m.point("ne");
  const NamedPoint* sw = m.point("sw");
  ASSERT_NE(ne, nullptr);
  ASSERT_NE(sw, nullptr);
  EXPECT_NEAR(ne->position.x, 10.5, 1e-9);
  EXPECT_NEAR(ne->position.y, 2.5, 1e-9);
  EXPECT_NEAR(sw->position.x, 3.5, 1e-9);
  EXPECT_NEAR(sw->position.y, 11.5, 1e-9);
  EXPECT_TRUE(m.is_water(ne->position));
  EXPECT_TRUE(m.is_water(sw->position));
}

TEST(PolygonArea, ShoelaceOuterMinusHoles) {
  EXPECT_DOUBLE_EQ(polygon_area_m2(square(-500, 20, 1000)), 1e6);
  EXPECT_DOUBLE_EQ(polygon_area_m2(l_shape()), 7.5e5);
  Polygon l = l_shape();
  std::reverse(l.outer.begin(), l.outer.end());
  EXPECT_DOUBLE_EQ(polygon_area_m2(l), 7.5e5);
  Polygon p = square(0, 0, 1000);
  p.holes.push_back({{400, 400}, {400, 600}, {600, 600}, {600, 400}});
  EXPECT_DOUBLE_EQ(polygon_area_m2(p), 1e6 - 4e4);
  Polygon closed = square(0, 0, 1000);
  closed.outer.push_back(closed.outer.front());
  EXPECT_DOUBLE_EQ(polygon_area_m2(closed), 1e6);
}

TEST(PolygonRasterise, RingWithTooFewVerticesThrowsNamingIt) {
  Polygon bad{{{0, 0}, {1000, 0}, {0, 0}}, {}};
  const std::string msg = message_of([&] { rasterise_lake({square(0, 0, 100), bad}, {}, "x"); });
  EXPECT_NE(msg.find("polygon 1 outer ring"), std::string::npos) << msg;
  EXPECT_NE(msg.find(">= 3"), std::string::npos) << msg;
  Polygon bad_hole = square(0, 0, 1000);
  bad_hole.holes.push_back({{1, 1}, {2, 2}});
  const std::string msg2 = message_of([&] { rasterise_lake({bad_hole}, {}, "x"); });
  EXPECT_NE(msg2.find("polygon 0 hole 0"), std::string::npos) << msg2;
}

TEST(PolygonRasterise, NonFiniteVertexThrows) {
  Polygon p = square(0, 0, 1000);
  p.outer[2].x = std::numeric_limits<double>::quiet_NaN();
  const std::string msg = message_of([&] { rasterise_lake({p}, {}, "x"); });
  EXPECT_NE(msg.find("vertex 2 is not finite"), std::string::npos) << msg;
}

TEST(PolygonRasterise, NonPositiveCellSizeThrows) {
  const std::string msg = message_of([&] { rasterise_lake({square(0, 0, 1000)}, spec(0, 0), "x"); });
  EXPECT_NE(msg.find("cell size"), std::string::npos) << msg;
  EXPECT_THROW(rasterise_lake({square(0, 0, 1000)}, spec(-5, 0), "x"), std::invalid_argument);
  EXPECT_THROW(rasterise_lake({square(0, 0, 1000)}, spec(100, -1), "x"), std::invalid_argument);
}

TEST(PolygonRasterise, NothingInsideThrows) {
  // A 30 m sliver in 100 m cells: no cell centre falls inside it.
  const Polygon sliver{{{0, 0}, {30, 0}, {0, 30}}, {}};
  const std::string msg = message_of([&] { rasterise_lake({sliver}, spec(100, 0), "tiny"); });
  EXPECT_NE(msg.find("nothing inside"), std::string::npos) << msg;
  EXPECT_NE(msg.find("tiny"), std::string::npos) << msg;
  const std::string msg2 = message_of([] { rasterise_lake({}, {}, "empty"); });
  EXPECT_NE(msg2.find("no polygon"), std::string::npos) << msg2;
}

TEST(PolygonRasterise, AbsurdGridSizeIsRefused) {
  const std::string msg =
      message_of([&] { rasterise_lake({square(0, 0, 1e7)}, spec(0.5, 0), "huge"); });
  EXPECT_NE(msg.find("grid would be"), std::string::npos) << msg;
}

}  // namespace
}  // namespace aquafel
