#include "aquafel/core/map.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace aquafel {

std::string join_problems(const std::vector<std::string>& problems) {
  std::ostringstream out;
  for (std::size_t i = 0; i < problems.size(); ++i) out << (i ? "; " : "") << problems[i];
  return out.str();
}

LakeMap::LakeMap(int width, int height, std::vector<std::uint8_t> water, double cell_size_m,
                 std::string name, std::vector<NamedPoint> points)
    : width_(width),
      height_(height),
      cell_size_m_(cell_size_m),
      name_(std::move(name)),
      points_(std::move(points)),
      water_(std::move(water)) {
  if (width_ <= 0 || height_ <= 0) throw std::invalid_argument("map: width and height must be > 0");
  if (water_.size() != static_cast<std::size_t>(width_) * height_)
    throw std::invalid_argument("map: occupancy has " + std::to_string(water_.size()) +
                                " cells, expected width*height = " +
                                std::to_string(width_ * height_));
  if (!(cell_size_m_ > 0)) throw std::invalid_argument("map: cell size must be > 0 m");
  index_.assign(water_.size(), -1);
  min_x_ = width_;
  min_y_ = height_;
  max_x_ = max_y_ = -1;
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) {
      if (!water_[y * width_ + x]) continue;
      index_[y * width_ + x] = static_cast<int>(cells_.size());
      cells_.push_back({x, y});
      min_x_ = std::min(min_x_, x);
      max_x_ = std::max(max_x_, x);
      min_y_ = std::min(min_y_, y);
      max_y_ = std::max(max_y_, y);
    }
  if (cells_.empty()) throw std::invalid_argument("map '" + name_ + "' has no water cell");
}

bool LakeMap::cells_from_lonlat(double lon, double lat, Vec2* out) const {
  if (!has_geo_ || !geo_.projection) return false;
  const Vec2 m = geo_.projection->to_metres(lon, lat);
  *out = {(m.x - geo_.west_m) / cell_size_m_, (geo_.north_m - m.y) / cell_size_m_};
  return true;
}

bool LakeMap::lonlat_from_cells(Vec2 c, double* lon, double* lat) const {
  if (!has_geo_ || !geo_.projection) return false;
  geo_.projection->to_lonlat({geo_.west_m + c.x * cell_size_m_, geo_.north_m - c.y * cell_size_m_}, lon, lat);
  return true;
}

const NamedPoint* LakeMap::point(const std::string& name) const {
  for (const auto& p : points_)
    if (p.name == name) return &p;
  return nullptr;
}

}  // namespace aquafel
