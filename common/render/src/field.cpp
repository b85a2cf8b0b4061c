// write_field_png / write_panels_png: map coloured by value, colour bar with 5 ticks, title.
#include <algorithm>
#include <cmath>
#include <limits>

#include "draw.hpp"

namespace aquafel::render {
namespace {

using namespace detail;

constexpr int kTicks = 5;
constexpr double kBarGap = 16.0;
constexpr double kBarWidth = 16.0;
constexpr double kMinBarHeight = 120.0;

struct FieldLayout {
  double width = 0.0;  ///< whole panel, px
  double height = 0.0;
  MapGeometry map;  ///< relative to the panel's top-left corner
  double bar_x = 0.0, bar_y = 0.0, bar_h = 0.0;
  double ticks_x = 0.0, label_x = 0.0;
  double vmin = 0.0, vmax = 1.0;
  std::vector<double> tick_values;
  std::vector<std::string> tick_labels;
};

std::string check_field(const FieldFigure& f) {
  const Raster& r = f.raster;
  if (r.width <= 0 || r.height <= 0 || r.width > 10000 || r.height > 10000) {
    return "raster size " + std::to_string(r.width) + "x" + std::to_string(r.height) +
           " is not in 1..10000 cells per side";
  }
  const std::size_t cells = std::size_t(r.width) * std::size_t(r.height);
  if (r.values.size() != cells) {
    return "raster values.size() is " + std::to_string(r.values.size()) +
           " but width*height is " + std::to_string(cells) + " (" + std::to_string(r.width) + "x" +
           std::to_string(r.height) + ")";
  }
  if (f.cell_px < 1 || f.cell_px > 64) {
    return "cell_px " + std::to_string(f.cell_px) + " is not in 1..64";
  }
  if (double(std::max(r.width, r.height)) * f.cell_px > kMaxImageSide) {
    return "map of " + std::to_string(r.width) + "x" + std::to_string(r.height) + " cells at " +
           std::to_string(f.cell_px) + " px/cell is too large";
  }
  if (std::isinf(f.vmin) || std::isinf(f.vmax)) return "vmin / vmax must be finite or NaN";
  if (f.vmin > f.vmax) {
    return "vmin " + format_number(f.vmin, 6) + " is greater than vmax " + format_number(f.vmax, 6);
  }
  if (!std::isfinite(f.cell_size_m) || f.cell_size_m < 0.0) return "cell_size_m must be >= 0";
  return check_overlays(f.tracks, f.labels);
}

/// Colour range: given limits, else those of the finite data; never empty.
void resolve_range(const FieldFigure& f, double& lo, double& hi) {
  lo = std::numeric_limits<double>::infinity();
  hi = -lo;
  for (double v : f.raster.values) {
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (!std::isnan(f.vmin)) lo = f.vmin;
  if (!std::isnan(f.vmax)) hi = f.vmax;
  if (!std::isfinite(lo) && !std::isfinite(hi)) {  // no finite data, no limits
    lo = 0.0;
    hi = 1.0;
  } else if (!std::isfinite(lo)) {
    lo = hi - 1.0;
  } else if (!std::isfinite(hi)) {
    hi = lo + 1.0;
  }
  if (lo > hi) std::swap(lo, hi);  // only one limit given, beyond the data
  if (lo == hi) {
    const double d = lo == 0.0 ? 1.0 : 0.1 * std::fabs(lo);
    lo -= d;
    hi += d;
  }
}

FieldLayout layout_field(cairo_t* cr, const FieldFigure& f) {
  FieldLayout L;
  const Margins m = map_margins(f.cell_size_m, !f.tracks.empty());
  L.map = {m.left, kTitleHeight, f.cell_px, f.raster.width, f.raster.height};
  resolve_range(f, L.vmin, L.vmax);
  for (int k = 0; k < kTicks; ++k) {
    L.tick_values.push_back(L.vmin + (L.vmax - L.vmin) * k / (kTicks - 1));
  }
  L.tick_labels = format_ticks(L.tick_values, L.vmax - L.vmin);
  double tick_w = 0.0;
  for (const auto& s : L.tick_labels) tick_w = std::max(tick_w, text_width(cr, s, kTickFont, false));

  L.bar_x = L.map.x0 + L.map.width_px() + kBarGap;
  const double label_w = text_width(cr, f.colorbar_label, kTickFont, false);
  L.bar_h = std::max({L.map.height_px(), kMinBarHeight, label_w + 16.0});
  L.bar_y = L.map.y0;
  L.ticks_x = L.bar_x + kBarWidth + 8.0;
  double right = L.ticks_x + tick_w + 10.0;
  if (!f.colorbar_label.empty()) {
    L.label_x = L.ticks_x + tick_w + 8.0 + kTickFont;
    right = L.label_x + 10.0;
  }
  const double title_w = text_width(cr, f.title, kTitleFont, true);
  L.width = std::ceil(std::max(right, title_w + 20.0));
  L.height = std::ceil(kTitleHeight + std::max(L.map.height_px() + m.bottom, L.bar_h + 14.0));
  return L;
}

void draw_colorbar(cairo_t* cr, const FieldFigure& f, const FieldLayout& L) {
  cairo_save(cr);
  cairo_pattern_t* grad = cairo_pattern_create_linear(0.0, L.bar_y + L.bar_h, 0.0, L.bar_y);
  constexpr int kStops = 64;
  for (int i = 0; i <= kStops; ++i) {
    const double t = double(i) / kStops;
    const Rgb c = colormap_rgb(f.colormap, t);
    cairo_pattern_add_color_stop_rgb(grad, t, c.r, c.g, c.b);
  }
  cairo_rectangle(cr, L.bar_x, L.bar_y, kBarWidth, L.bar_h);
  cairo_set_source(cr, grad);
  cairo_fill(cr);
  cairo_pattern_destroy(grad);
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, L.bar_x - 0.5, L.bar_y - 0.5, kBarWidth + 1.0, L.bar_h + 1.0);
  cairo_stroke(cr);
  for (int k = 0; k < kTicks; ++k) {
    const double t = double(k) / (kTicks - 1);
    const double y = std::round(L.bar_y + (1.0 - t) * L.bar_h) + 0.5;
    cairo_move_to(cr, L.bar_x + kBarWidth, y);
    cairo_line_to(cr, L.bar_x + kBarWidth + 5.0, y);
    cairo_stroke(cr);
    draw_text(cr, L.tick_labels[std::size_t(k)], L.ticks_x, y + 4.0, kTickFont, false, Align::kLeft);
  }
  draw_text_vertical(cr, f.colorbar_label, L.label_x, L.bar_y + L.bar_h / 2.0, kTickFont);
  cairo_restore(cr);
}

void draw_field(cairo_t* cr, const FieldFigure& f, const FieldLayout& L) {
  const Raster& r = f.raster;
  const MapGeometry& g = L.map;
  const double span = L.vmax - L.vmin;
  fill_cells(cr, g, [&](int x, int y) {
    const double v = r.values[std::size_t(y) * std::size_t(r.width) + x];
    if (std::isnan(v)) return kLand;
    return colormap_rgb(f.colormap, (v - L.vmin) / span);
  });
  std::vector<int> groups(r.values.size());
  for (std::size_t i = 0; i < groups.size(); ++i) groups[i] = std::isnan(r.values[i]) ? -2 : 0;
  draw_boundaries(cr, g, groups, kCoast, 1.0);
  draw_frame(cr, g);
  draw_axes_km(cr, g, f.cell_size_m);
  draw_tracks(cr, g, f.tracks);
  draw_named_points(cr, g, f.labels);
  if (!f.tracks.empty()) {
    draw_track_key(cr, g.x0, g.y0 + g.height_px() + (f.cell_size_m > 0.0 ? 52.0 : 18.0));
  }
  draw_colorbar(cr, f, L);
  // Title centred over the map when it fits there, else over the panel.
  const double title_w = text_width(cr, f.title, kTitleFont, true);
  double cx = g.x0 + g.width_px() / 2.0;
  if (cx - title_w / 2.0 < 6.0 || cx + title_w / 2.0 > L.width - 6.0) cx = L.width / 2.0;
  draw_text(cr, f.title, cx, 22.0, kTitleFont, true, Align::kCentre);
}

std::string where(const std::string& path) { return " for '" + path + "'"; }

Status write_fields(const std::string& path, const std::vector<const FieldFigure*>& panels) {
  if (panels.empty()) return Status::Invalid("render: no panels to draw" + where(path));
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const std::string problem = check_field(*panels[i]);
    if (!problem.empty()) {
      const std::string which = panels.size() > 1 ? "panel " + std::to_string(i) + ": " : "";
      return Status::Invalid("render: " + which + problem + where(path));
    }
  }
  std::vector<FieldLayout> layouts;
  double width = 0.0, height = 0.0;
  {
    Canvas measure(1, 1);
    for (const FieldFigure* f : panels) {
      layouts.push_back(layout_field(measure.cr(), *f));
      width += layouts.back().width;
      height = std::max(height, layouts.back().height);
    }
  }
  if (width > kMaxImageSide || height > kMaxImageSide) {
    return Status::Invalid("render: image of " + format_number(width, 6) + "x" +
                           format_number(height, 6) + " px is too large" + where(path));
  }
  Canvas canvas(static_cast<int>(width), static_cast<int>(height));
  double x = 0.0;
  for (std::size_t i = 0; i < panels.size(); ++i) {
    cairo_save(canvas.cr());
    cairo_translate(canvas.cr(), x, 0.0);
    draw_field(canvas.cr(), *panels[i], layouts[i]);
    cairo_restore(canvas.cr());
    x += layouts[i].width;
  }
  return canvas.write_png(path);
}

}  // namespace

Status write_panels_png(const std::string& path, const std::vector<FieldFigure>& panels) {
  std::vector<const FieldFigure*> ptrs;
  for (const FieldFigure& f : panels) ptrs.push_back(&f);
  return write_fields(path, ptrs);
}

Status write_field_png(const std::string& path, const FieldFigure& fig) {
  return write_fields(path, {&fig});
}

}  // namespace aquafel::render
