#pragma once
/// Lake outlines as polygons in local metres, and their rasterisation into a LakeMap.
///
/// Frames: a Polygon is in local metres with x east and y NORTH (a map projection's frame). The
/// LakeMap it produces is in cells, x = column (east), y = row counted from the TOP (row 0 is the
/// northmost row), so the metres -> cells transform flips y:
///   cell_x = (x_m - west_m) / cell_size_m,   cell_y = (north_m - y_m) / cell_size_m
/// where west_m / north_m are the grid's west and north edges (bounding box of the lake, grown by
/// the margin).
#include <string>
#include <vector>

#include "aquafel/core/map.hpp"
#include "aquafel/core/types.hpp"

namespace aquafel {

/// A lake outline in local metres: x east, y north. Outer ring + optional holes (islands).
/// Rings are lists of vertices, open or closed (a last vertex equal to the first is ignored);
/// winding order does not matter. Holes are expected to lie inside the outer ring.
struct Polygon {
  std::vector<Vec2> outer;
  std::vector<std::vector<Vec2>> holes;
};

/// How to rasterise an outline: the cell side and the land border added on every side of the
/// lake's bounding box (so boats' neighbourhoods never leave the grid).
struct RasterSpec {
  double cell_size_m = 100.0;
  double margin_m = 200.0;
};

/// True when point `p_m` (metres) lies inside `ring` by the even-odd crossing rule. Edges are
/// taken half-open in y, so horizontal edges never count and a vertex is never counted twice.
bool ring_contains(const std::vector<Vec2>& ring, Vec2 p_m);

/// True when `p_m` is inside the outer ring and outside every hole.
bool polygon_contains(const Polygon& p, Vec2 p_m);

/// A cell is water when its centre is inside some polygon's outer ring and outside its holes (even-odd
/// crossing test, robust for points on horizontal edges). The grid covers the polygons' bounding box
/// plus margin on every side; row 0 is the northmost row. Named points are given in metres and converted
/// to continuous cell coordinates (same transform). Throws std::invalid_argument naming the problem
/// (ring with < 3 vertices, non-finite vertex, non-positive cell size, nothing inside).
/// The grid's west edge is bbox.min_x - margin and its north edge is bbox.max_y + margin; width and
/// height are rounded up to whole cells (the extra fraction of a cell goes to the east / south).
/// A grid of more than 100 million cells is refused (almost always degrees taken for metres).
LakeMap rasterise_lake(const std::vector<Polygon>& lake, const RasterSpec& spec, std::string name,
                       const std::vector<NamedPoint>& points_m = {});

/// Area of a polygon in m^2 (outer minus holes, shoelace).
double polygon_area_m2(const Polygon& p);

}  // namespace aquafel
