#pragma once
/// Ground truth of the pollution field: the paper's Shekel benchmark (Eq. shekel, norm).
/// f(x,y) = sum_i 1 / (c_i + (x - x_i)^2 + (y - y_i)^2) in cell units, evaluated on every cell of
/// the map rectangle (land included) and min-max normalised over that rectangle, so on water the
/// maximum is 1 and the minimum is slightly above 0 (the "water_min" check value).
#include <cstdint>
#include <vector>

#include "aquafel/core/map.hpp"

namespace aquafel {

struct ShekelPeak {
  double x = 0.0;  ///< cells
  double y = 0.0;  ///< cells
  double c = 0.0;  ///< cells^2; larger = lower and wider peak
};

/// A scalar field on the whole map rectangle. A sample at continuous position p reads the value
/// of cell_of(p) (noise-free); positions outside the rectangle read 0.
///
/// Moving pollution: a Shekel field may drift. Its peaks move at `drift()` cells per unit of the
/// mission clock, which counts the cells a boat at the mission's speed travels (lock-step: the
/// sampling vehicle's own distance; real time: elapsed mission seconds x speed / cell size), so
/// a drift of speed_mps at heading h is (sin h, -cos h) x speed_mps / boat speed (cells grow
/// east and south). The field keeps the clock-0 min-max normalisation. values() and at() are the
/// field at clock 0; at_clock() is the field at any clock.
class GroundTruth {
 public:
  GroundTruth(int width, int height, std::vector<double> values);
  int width() const { return width_; }
  int height() const { return height_; }
  double at(Cell c) const {
    return (c.x < 0 || c.y < 0 || c.x >= width_ || c.y >= height_) ? 0.0
                                                                   : values_[c.y * width_ + c.x];
  }
  double sample(Vec2 p) const { return at(cell_of(p)); }
  const std::vector<double>& values() const { return values_; }
  /// Values on the map's water cells, in water-index order.
  std::vector<double> on_water(const LakeMap& map) const;
  /// Minimum over the water cells.
  double water_min(const LakeMap& map) const;

  bool drifting() const { return !peaks_.empty() && (drift_.x != 0.0 || drift_.y != 0.0); }
  Vec2 drift() const { return drift_; }
  /// The value a sample at p reads at mission clock `clock` (at(cell_of(p)) unless drifting).
  double sample_at(Vec2 p, double clock) const;
  /// The field at mission clock `clock` (a copy of this one unless drifting).
  GroundTruth at_clock(double clock) const;

 private:
  friend GroundTruth shekel_truth(const LakeMap& map, const std::vector<ShekelPeak>& peaks, Vec2 drift);
  double shekel_at(Cell c, double clock) const;  ///< the normalised drifting field
  int width_, height_;
  std::vector<double> values_;
  std::vector<ShekelPeak> peaks_;  ///< a Shekel field's peaks at clock 0 (empty: a given grid)
  double fmin_ = 0.0, range_ = 1.0;  ///< its clock-0 normalisation
  Vec2 drift_;                     ///< cells per unit of mission clock
};

/// Shekel field of the peaks over the map rectangle, min-max normalised over the rectangle; its
/// peaks drift by `drift` cells per unit of mission clock (GroundTruth).
GroundTruth shekel_truth(const LakeMap& map, const std::vector<ShekelPeak>& peaks, Vec2 drift = {});

/// The drift of a current of `speed_mps` towards compass heading `heading_deg` (0 north, 90
/// east), in cells per unit of mission clock for boats at `boat_speed_mps`.
Vec2 drift_velocity(double speed_mps, double heading_deg, double boat_speed_mps);

/// The paper's generator rules, seeded: peaks near the map's named inlets (uniformly within
/// `inlet_radius` cells of the inlet, on water), number of peaks from the fleet size, c uniform in
/// [c_min, c_max).
struct TruthGeneratorConfig {
  int vehicles = 4;
  std::uint64_t seed = 1;
  double c_min = 120.0;
  double c_max = 520.0;
  double inlet_radius = 10.0;  ///< cells
  /// false (authors' code): M in [2, V-1] (M = 2 for V = 2); true (paper's text): M in [2, V].
  bool peaks_up_to_fleet_size = false;
  /// Inlet names to use; empty = every named point of the map.
  std::vector<std::string> inlets;
  std::vector<std::string> validate() const;
};

/// Throws std::invalid_argument naming the problem (no inlet on the map, an inlet without water
/// within the radius, more distinct zones needed than inlets).
std::vector<ShekelPeak> generate_peaks(const LakeMap& map, const TruthGeneratorConfig& config);

}  // namespace aquafel
