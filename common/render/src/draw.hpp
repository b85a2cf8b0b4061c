#pragma once
/// Internal drawing helpers of aquafel::render (cairo is private to this library).
#include <cairo.h>

#include <cstddef>
#include <string>
#include <vector>

#include "aquafel/render/figures.hpp"

namespace aquafel::render::detail {

struct Rgb {
  double r = 0.0;
  double g = 0.0;
  double b = 0.0;
};

inline constexpr Rgb kLand{0.83, 0.83, 0.83};
inline constexpr Rgb kCoast{0.35, 0.35, 0.35};
inline constexpr double kTitleFont = 15.0;
inline constexpr double kTickFont = 11.0;
inline constexpr double kLabelFont = 10.0;
inline constexpr int kMaxImageSide = 16000;

// --- colours and numbers (colormap.cpp) ---
/// Colour of t in [0, 1] (clamped) on a colour map.
Rgb colormap_rgb(Colormap cm, double t);
/// Priority colour: 0 = lowest (green) ... 0.5 yellow ... 1 = highest (red).
Rgb priority_rgb(double t);
/// Distinct colour of vehicle i (cycles).
Rgb track_rgb(std::size_t i);
/// Labels for tick values spanning `span`: the fewest significant digits (>= 2) that keep every
/// label within 1% of span of its value.
std::vector<std::string> format_ticks(const std::vector<double>& values, double span);
/// "%.<digits>g" without "-0".
std::string format_number(double v, int digits);

// --- cairo canvas and text (canvas.cpp) ---
/// An ARGB image surface with a white background, or a 1x1 one for measuring text.
class Canvas {
 public:
  Canvas(int width, int height);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;
  cairo_t* cr() const { return cr_; }
  /// Non-empty when the surface could not be created.
  std::string error() const;
  /// Writes the PNG; Status::Invalid naming the path on failure.
  Status write_png(const std::string& path) const;

 private:
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

enum class Align { kLeft, kCentre, kRight };

void set_rgb(cairo_t* cr, Rgb c);
void set_font(cairo_t* cr, double size, bool bold);
double text_width(cairo_t* cr, const std::string& text, double size, bool bold);
/// Text whose baseline starts/centres/ends at (x, y); halo = white outline for legibility on maps.
void draw_text(cairo_t* cr, const std::string& text, double x, double y, double size, bool bold,
               Align align, bool halo = false);
/// Text rotated 90 degrees counter-clockwise (reads upwards), centred vertically on y, its
/// baseline on the vertical line x (the glyphs extend to the left of x).
void draw_text_vertical(cairo_t* cr, const std::string& text, double x, double y, double size);

// --- map overlays (overlays.cpp) ---
/// Where a grid is drawn: cell (0, 0) top-left corner at pixel (x0, y0).
struct MapGeometry {
  double x0 = 0.0;
  double y0 = 0.0;
  int cell_px = 1;
  int width = 0;   ///< cells
  int height = 0;  ///< cells
  double width_px() const { return double(width) * cell_px; }
  double height_px() const { return double(height) * cell_px; }
  double px(double x_cells) const { return x0 + x_cells * cell_px; }
  double py(double y_cells) const { return y0 + y_cells * cell_px; }
};

/// Fills every cell (x, y) of the map with colour_of(x, y).
template <class ColourOf>
void fill_cells(cairo_t* cr, const MapGeometry& g, ColourOf colour_of) {
  cairo_save(cr);
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      set_rgb(cr, colour_of(x, y));
      cairo_rectangle(cr, g.px(x), g.py(y), g.cell_px, g.cell_px);
      cairo_fill(cr);
    }
  }
  cairo_restore(cr);
}
/// Draws boundary lines between cells of different groups (-2 = land is never outlined against the
/// outside). groups is row-major width*height.
void draw_boundaries(cairo_t* cr, const MapGeometry& g, const std::vector<int>& groups, Rgb colour,
                     double line_width);
void draw_frame(cairo_t* cr, const MapGeometry& g);
/// Tick marks and labels in km below and left of the map (cell_size_m > 0).
void draw_axes_km(cairo_t* cr, const MapGeometry& g, double cell_size_m);
/// Lines of every track (own colour, dark halo), then start (black) and end (red) dots.
void draw_tracks(cairo_t* cr, const MapGeometry& g, const std::vector<Track>& tracks);
/// A one-line key "o start  o end" with its left end at (x, baseline y).
void draw_track_key(cairo_t* cr, double x, double y);
void draw_named_points(cairo_t* cr, const MapGeometry& g, const std::vector<NamedPoint>& labels);
/// Problem with the tracks / labels ("" when none): non-finite points.
std::string check_overlays(const std::vector<Track>& tracks, const std::vector<NamedPoint>& labels);

/// Space the optional axes and track key need around a map.
struct Margins {
  double left = 0.0;
  double bottom = 0.0;
};
Margins map_margins(double cell_size_m, bool has_tracks);
/// Pixel room a title needs above the map.
inline constexpr double kTitleHeight = 34.0;

}  // namespace aquafel::render::detail
