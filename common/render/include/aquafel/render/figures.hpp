#pragma once
/// PNG figures of a lake map in the style of the AquaFeL-PSO paper: land light grey, water coloured
/// by value with a colour bar, a title, optional vehicle trajectories (one colour per vehicle, start
/// = black dot, end = red dot) and optional named points.
///
/// Coordinates are in **cells** (see aquafel/core/types.hpp): x = column (east), y = row counted
/// from the top of the grid. A continuous position p is drawn at pixel p * cell_px, so the centre
/// of cell (i, j) is the position (i + 0.5, j + 0.5).
///
/// Every function returns Status::Invalid (message naming the problem and the path) on bad input
/// or when the file cannot be written; nothing is written in that case except for write errors.
#include <cmath>
#include <string>
#include <vector>

#include "aquafel/core/types.hpp"

namespace aquafel::render {

/// Perceptually uniform colour maps (matplotlib's), low values first.
enum class Colormap { kViridis, kMagma, kCividis };

/// A field on the grid: row-major, index y * width + x, y from the top. NaN = land (light grey).
/// +-inf are clamped to the ends of the colour bar.
struct Raster {
  int width = 0;
  int height = 0;
  std::vector<double> values;
};

/// One vehicle's path, continuous positions in cells.
struct Track {
  std::vector<Vec2> points;
};

struct FieldFigure {
  std::string title;
  std::string colorbar_label;  ///< e.g. "normalised concentration" or "std"; "" = none
  Raster raster;
  Colormap colormap = Colormap::kViridis;
  double vmin = NAN;  ///< NaN = minimum of the finite data
  double vmax = NAN;  ///< NaN = maximum of the finite data
  std::vector<Track> tracks;       ///< optional
  std::vector<NamedPoint> labels;  ///< optional, small text + marker
  int cell_px = 5;                 ///< pixels per cell, 1..64
  double cell_size_m = 0.0;        ///< > 0: draw x / y axis ticks in km (100 for Ypacarai)
};

/// One field figure (map + colour bar + title).
Status write_field_png(const std::string& path, const FieldFigure& fig);

struct ZoneFigure {
  std::string title;
  int width = 0;
  int height = 0;
  /// Row-major: -2 land, -1 water outside every zone, k >= 0 zone index (< priority.size()).
  std::vector<int> zone_of_cell;
  /// Per zone, higher = more urgent; colour red (highest) ... yellow ... green (lowest). The
  /// legend lists "zone k (priority p)".
  std::vector<double> priority;
  /// Per zone (empty or priority.size() entries), marked with a cross and the zone number.
  std::vector<Vec2> centres;
  std::vector<Track> tracks;  ///< optional
  int cell_px = 5;            ///< pixels per cell, 1..64
  double cell_size_m = 0.0;   ///< > 0: draw x / y axis ticks in km
};

/// Zones coloured by priority, with their centres and a legend.
Status write_zones_png(const std::string& path, const ZoneFigure& fig);

/// Several panels side by side (e.g. truth | estimate | std), each with its own title and colour
/// bar, same layout rules as write_field_png. At least one panel.
Status write_panels_png(const std::string& path, const std::vector<FieldFigure>& panels);

}  // namespace aquafel::render
