#pragma once
/// Lake occupancy grid: which cells are water, the water-cell index (y-major order, the order of
/// every grid the system exchanges), named points, and the rectangle's metric size.
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "aquafel/core/types.hpp"

namespace aquafel {

/// Lon/lat <-> local metres (x east, y north) of a georeference. The core only declares it; the
/// one implementation is PROJ through GDAL at the edge (aquafel/io/geo.hpp).
class GeoProjection {
 public:
  virtual ~GeoProjection() = default;
  /// Local metres of a WGS84 longitude / latitude (degrees).
  virtual Vec2 to_metres(double lon_deg, double lat_deg) const = 0;
  virtual void to_lonlat(Vec2 metres, double* lon_deg, double* lat_deg) const = 0;
};

/// Where the grid lies on Earth (maps drawn from lon/lat outlines): a local projection about
/// (lon0, lat0) with the grid's top-left corner at local metres (west, north).
struct GeoReference {
  double lon0_deg = 0.0, lat0_deg = 0.0;
  double west_m = 0.0, north_m = 0.0;  ///< local metres (x east, y north) of the top-left corner
  std::shared_ptr<const GeoProjection> projection;  ///< lon/lat <-> those metres (null: none)
};

class LakeMap {
 public:
  /// `water[y * width + x]` != 0 means water. Throws std::invalid_argument on inconsistent
  /// sizes, a non-positive cell size or a map without water.
  LakeMap(int width, int height, std::vector<std::uint8_t> water, double cell_size_m,
          std::string name = "lake", std::vector<NamedPoint> points = {});

  int width() const { return width_; }
  int height() const { return height_; }
  double cell_size_m() const { return cell_size_m_; }
  const std::string& name() const { return name_; }
  const std::vector<NamedPoint>& points() const { return points_; }
  /// The point with this name, or nullptr.
  const NamedPoint* point(const std::string& name) const;

  bool in_bounds(Cell c) const { return c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_; }
  bool is_water(Cell c) const { return in_bounds(c) && water_[flat(c)] != 0; }
  bool is_water(Vec2 p) const { return is_water(cell_of(p)); }
  /// Index of a water cell in water_cells(), or -1 for land / outside.
  int water_index(Cell c) const { return in_bounds(c) ? index_[flat(c)] : -1; }
  /// Water cells in y-major order (outer loop y = 0.., inner loop x = 0..).
  const std::vector<Cell>& water_cells() const { return cells_; }
  /// The position (cells) the roles give a water cell as a target: its corner (x, y), as the
  /// authors' code does (REFERENCE), not its centre.
  Vec2 water_position(int water_index) const {
    const Cell c = cells_[static_cast<std::size_t>(water_index)];
    return {double(c.x), double(c.y)};
  }
  int num_water() const { return static_cast<int>(cells_.size()); }
  int flat(Cell c) const { return c.y * width_ + c.x; }
  const std::vector<std::uint8_t>& occupancy() const { return water_; }
  /// Bounding box of the water cells (inclusive).
  int min_water_x() const { return min_x_; }
  int max_water_x() const { return max_x_; }
  int min_water_y() const { return min_y_; }
  int max_water_y() const { return max_y_; }
  /// Georeference when the map came from lon/lat (nullptr otherwise).
  const GeoReference* georeference() const { return has_geo_ ? &geo_ : nullptr; }
  void set_georeference(const GeoReference& g) { geo_ = g, has_geo_ = true; }
  /// Continuous cell position of a lon/lat (needs a georeference with a projection; false otherwise).
  bool cells_from_lonlat(double lon_deg, double lat_deg, Vec2* cells) const;
  bool lonlat_from_cells(Vec2 cells, double* lon_deg, double* lat_deg) const;
  /// Area of water in km^2.
  double water_area_km2() const {
    return num_water() * cell_size_m_ * cell_size_m_ / 1e6;
  }

 private:
  int width_;
  int height_;
  double cell_size_m_;
  std::string name_;
  std::vector<NamedPoint> points_;
  std::vector<std::uint8_t> water_;
  std::vector<int> index_;
  std::vector<Cell> cells_;
  int min_x_ = 0, max_x_ = 0, min_y_ = 0, max_y_ = 0;
  GeoReference geo_;
  bool has_geo_ = false;
};

/// True when the straight segment a -> b (cells) enters no land cell and stays on the grid: every
/// cell whose interior it crosses is water (grid traversal, Amanatides & Woo 1987; O(cells
/// crossed)). Passing exactly through a cell corner touches neither of the two cells beside it.
bool segment_on_water(const LakeMap& map, Vec2 a, Vec2 b);

}  // namespace aquafel
