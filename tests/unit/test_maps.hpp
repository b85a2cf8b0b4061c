#pragma once
/// Small hand-made lakes and helpers shared by the core unit tests. Frame: cells, x = column,
/// y = row from the top; `water[y * width + x]`.
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "aquafel/core/map.hpp"
#include "aquafel/core/messages.hpp"

namespace aquafel::test {

/// A map whose water cells are those where `is_water(x, y)` holds.
inline LakeMap map_from(int width, int height, const std::function<bool(int, int)>& is_water,
                        std::string name = "test", std::vector<NamedPoint> points = {}) {
  std::vector<std::uint8_t> w(std::size_t(width) * height, 0);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) w[std::size_t(y) * width + x] = is_water(x, y) ? 1 : 0;
  return LakeMap(width, height, std::move(w), 100.0, std::move(name), std::move(points));
}

/// Every cell is water.
inline LakeMap rectangle_map(int width, int height, std::vector<NamedPoint> points = {}) {
  return map_from(
      width, height, [](int, int) { return true; }, "rectangle", std::move(points));
}

/// An ellipse inscribed in the rectangle with a land border of one cell: cell (x, y) is water
/// when its centre lies inside the ellipse with semi-axes (width/2 - 1, height/2 - 1).
inline LakeMap ellipse_map(int width, int height, std::vector<NamedPoint> points = {}) {
  const double cx = width / 2.0, cy = height / 2.0, a = width / 2.0 - 1.0, b = height / 2.0 - 1.0;
  return map_from(
      width, height,
      [&](int x, int y) {
        const double u = (x + 0.5 - cx) / a, v = (y + 0.5 - cy) / b;
        return u * u + v * v <= 1.0;
      },
      "ellipse", std::move(points));
}

/// An L-shaped lake in a width x height rectangle with a land border of one cell: the southern
/// half (rows >= height/2) plus the western half of the northern half (x < width/2).
inline LakeMap l_shape_map(int width, int height) {
  return map_from(
      width, height,
      [&](int x, int y) {
        if (x < 1 || y < 1 || x >= width - 1 || y >= height - 1) return false;
        return y >= height / 2 || x < width / 2;
      },
      "l_shape");
}

/// A field on the water cells (water-index order) from a function of the cell.
inline std::vector<double> field_on_water(const LakeMap& map,
                                          const std::function<double(Cell)>& f) {
  std::vector<double> out;
  out.reserve(map.num_water());
  for (Cell c : map.water_cells()) out.push_back(f(c));
  return out;
}

/// Gaussian bump of height `h` and width `s` (cells) at cell `c0`.
inline double bump(Cell c, Cell c0, double h, double s) {
  const double dx = c.x - c0.x, dy = c.y - c0.y;
  return h * std::exp(-(dx * dx + dy * dy) / (2.0 * s * s));
}

/// A 30 x 20 map with a 26 x 16 square of water two cells inside its border.
inline LakeMap square_lake() {
  std::vector<std::uint8_t> water(30 * 20, 0);
  for (int y = 2; y < 18; ++y)
    for (int x = 2; x < 28; ++x) water[y * 30 + x] = 1;
  return LakeMap(30, 20, water, 100.0, "square");
}

/// A sample of `vehicle` at (x, y) cells (seq, tick and boot left at their defaults).
inline Sample sample(int vehicle, double x, double y, double value) {
  Sample s;
  s.vehicle = vehicle;
  s.position = {x, y};
  s.value = value;
  return s;
}

}  // namespace aquafel::test
