#pragma once
/// Basic value types of the core. One coordinate frame everywhere: **cells** of the lake grid.
/// x = column index (grows east), y = row index counted from the top of the grid (grows south).
/// A continuous position (Vec2) lies in cell (floor(x), floor(y)); one cell is LakeMap::cell_size_m()
/// metres on a side (100 m for the Ypacarai maps).
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace aquafel {

/// Continuous position or displacement, in cells.
struct Vec2 {
  double x = 0.0;
  double y = 0.0;
  Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
  Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
  Vec2 operator*(double s) const { return {x * s, y * s}; }
  bool operator==(Vec2 o) const { return x == o.x && y == o.y; }
  double norm() const { return std::hypot(x, y); }
};

/// Integer grid cell.
struct Cell {
  int x = 0;
  int y = 0;
  bool operator==(Cell o) const { return x == o.x && y == o.y; }
  bool operator!=(Cell o) const { return !(*this == o); }
};

/// The cell that contains a continuous position (truncation toward -inf).
inline Cell cell_of(Vec2 p) {
  return {static_cast<int>(std::floor(p.x)), static_cast<int>(std::floor(p.y))};
}
/// Centre of a cell as a continuous position.
inline Vec2 centre_of(Cell c) { return {c.x + 0.5, c.y + 0.5}; }
inline double distance(Vec2 a, Vec2 b) { return (a - b).norm(); }
inline double distance(Cell a, Cell b) { return std::hypot(double(a.x - b.x), double(a.y - b.y)); }

/// A named point of a map (an inlet, a town), in cells.
struct NamedPoint {
  std::string name;
  Vec2 position;
};

/// Outcome of an operation that can fail for expected reasons.
enum class StatusCode { kOk, kInvalidArgument, kNotFound, kNumericalFailure, kFailedPrecondition };

struct Status {
  StatusCode code = StatusCode::kOk;
  std::string message;
  bool ok() const { return code == StatusCode::kOk; }
  static Status Ok() { return {}; }
  static Status Invalid(std::string m) { return {StatusCode::kInvalidArgument, std::move(m)}; }
  static Status Numerical(std::string m) { return {StatusCode::kNumericalFailure, std::move(m)}; }
  static Status Precondition(std::string m) {
    return {StatusCode::kFailedPrecondition, std::move(m)};
  }
};

/// Joins every problem found by a validate() into one message ("" when none).
std::string join_problems(const std::vector<std::string>& problems);

}  // namespace aquafel
