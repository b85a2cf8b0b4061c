// Things drawn on top of a map: boundaries, frame, km axes, vehicle tracks, named points.
#include <algorithm>
#include <cmath>

#include "draw.hpp"

namespace aquafel::render::detail {
namespace {

constexpr Rgb kStartDot{0.0, 0.0, 0.0};
constexpr Rgb kEndDot{0.9, 0.0, 0.0};

void dot(cairo_t* cr, double x, double y, double radius, Rgb fill) {
  cairo_new_sub_path(cr);
  cairo_arc(cr, x, y, radius, 0.0, 2.0 * M_PI);
  set_rgb(cr, fill);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_set_line_width(cr, 1.2);
  cairo_stroke(cr);
}

double nice_step(double raw) {
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double n = raw / mag;
  return (n < 1.5 ? 1.0 : n < 3.5 ? 2.0 : n < 7.5 ? 5.0 : 10.0) * mag;
}

}  // namespace

void draw_boundaries(cairo_t* cr, const MapGeometry& g, const std::vector<int>& groups, Rgb colour,
                     double line_width) {
  cairo_save(cr);
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_SQUARE);
  auto at = [&](int x, int y) { return groups[std::size_t(y) * std::size_t(g.width) + x]; };
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      if (x + 1 < g.width && at(x, y) != at(x + 1, y)) {  // vertical edge on the right
        cairo_move_to(cr, g.px(x + 1), g.py(y));
        cairo_line_to(cr, g.px(x + 1), g.py(y + 1));
      }
      if (y + 1 < g.height && at(x, y) != at(x, y + 1)) {  // horizontal edge below
        cairo_move_to(cr, g.px(x), g.py(y + 1));
        cairo_line_to(cr, g.px(x + 1), g.py(y + 1));
      }
    }
  }
  set_rgb(cr, colour);
  cairo_set_line_width(cr, line_width);
  cairo_stroke(cr);
  cairo_restore(cr);
}

void draw_frame(cairo_t* cr, const MapGeometry& g) {
  cairo_save(cr);
  cairo_rectangle(cr, g.x0 - 0.5, g.y0 - 0.5, g.width_px() + 1.0, g.height_px() + 1.0);
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  cairo_restore(cr);
}

void draw_axes_km(cairo_t* cr, const MapGeometry& g, double cell_size_m) {
  if (!(cell_size_m > 0.0)) return;
  const double km_per_cell = cell_size_m / 1000.0;
  cairo_save(cr);
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  cairo_set_line_width(cr, 1.0);
  const double bottom = g.y0 + g.height_px();
  // x axis: along the bottom edge, 0 km at the west edge.
  const double x_extent = g.width * km_per_cell;
  const double x_step = nice_step(x_extent / 5.0);
  for (int k = 0; k * x_step <= x_extent * (1.0 + 1e-9); ++k) {
    const double px = std::round(g.px(k * x_step / km_per_cell)) + 0.5;
    cairo_move_to(cr, px, bottom + 1.0);
    cairo_line_to(cr, px, bottom + 5.0);
    cairo_stroke(cr);
    draw_text(cr, format_number(k * x_step, 3), px, bottom + 17.0, kTickFont, false, Align::kCentre);
  }
  draw_text(cr, "x (km)", g.x0 + g.width_px() / 2.0, bottom + 32.0, kTickFont, false,
            Align::kCentre);
  // y axis: along the west edge, 0 km at the north (top) edge, growing south.
  const double y_extent = g.height * km_per_cell;
  const double y_step = nice_step(y_extent / 5.0);
  double widest = 0.0;
  for (int k = 0; k * y_step <= y_extent * (1.0 + 1e-9); ++k) {
    const double py = std::round(g.py(k * y_step / km_per_cell)) + 0.5;
    cairo_move_to(cr, g.x0 - 1.0, py);
    cairo_line_to(cr, g.x0 - 5.0, py);
    cairo_stroke(cr);
    const std::string label = format_number(k * y_step, 3);
    widest = std::max(widest, text_width(cr, label, kTickFont, false));
    draw_text(cr, label, g.x0 - 7.0, py + 4.0, kTickFont, false, Align::kRight);
  }
  draw_text_vertical(cr, "y (km)", g.x0 - 10.0 - widest, g.y0 + g.height_px() / 2.0, kTickFont);
  cairo_restore(cr);
}

void draw_tracks(cairo_t* cr, const MapGeometry& g, const std::vector<Track>& tracks) {
  const double lw = std::clamp(0.4 * g.cell_px, 1.5, 3.0);
  cairo_save(cr);
  cairo_rectangle(cr, g.x0, g.y0, g.width_px(), g.height_px());
  cairo_clip(cr);
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    const auto& pts = tracks[i].points;
    if (pts.size() < 2) continue;
    for (const Vec2& p : pts) cairo_line_to(cr, g.px(p.x), g.py(p.y));
    cairo_set_source_rgba(cr, 0.0, 0.0, 0.0, 0.6);
    cairo_set_line_width(cr, lw + 2.0);
    cairo_stroke_preserve(cr);
    set_rgb(cr, track_rgb(i));
    cairo_set_line_width(cr, lw);
    cairo_stroke(cr);
  }
  const double r = std::max(3.0, lw + 1.5);
  for (const Track& t : tracks) {
    if (t.points.empty()) continue;
    dot(cr, g.px(t.points.front().x), g.py(t.points.front().y), r, kStartDot);
    dot(cr, g.px(t.points.back().x), g.py(t.points.back().y), r, kEndDot);
  }
  cairo_restore(cr);
}

void draw_track_key(cairo_t* cr, double x, double y) {
  cairo_save(cr);
  dot(cr, x + 4.0, y - 4.0, 4.0, kStartDot);
  draw_text(cr, "start", x + 12.0, y, kLabelFont, false, Align::kLeft);
  const double x2 = x + 18.0 + text_width(cr, "start", kLabelFont, false);
  dot(cr, x2 + 4.0, y - 4.0, 4.0, kEndDot);
  draw_text(cr, "end", x2 + 12.0, y, kLabelFont, false, Align::kLeft);
  cairo_restore(cr);
}

void draw_named_points(cairo_t* cr, const MapGeometry& g, const std::vector<NamedPoint>& labels) {
  cairo_save(cr);
  for (const NamedPoint& np : labels) {
    const double x = g.px(np.position.x);
    const double y = g.py(np.position.y);
    cairo_new_sub_path(cr);
    cairo_arc(cr, x, y, 2.5, 0.0, 2.0 * M_PI);
    cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
    const double w = text_width(cr, np.name, kLabelFont + 1.0, false);
    const bool fits_right = x + 5.0 + w <= g.x0 + g.width_px();
    const double ty = y - 4.0 < g.y0 + kLabelFont ? y + 12.0 : y - 4.0;
    draw_text(cr, np.name, fits_right ? x + 5.0 : x - 5.0, ty, kLabelFont + 1.0, false,
              fits_right ? Align::kLeft : Align::kRight, true);
  }
  cairo_restore(cr);
}

std::string check_overlays(const std::vector<Track>& tracks, const std::vector<NamedPoint>& labels) {
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    for (std::size_t j = 0; j < tracks[i].points.size(); ++j) {
      const Vec2& p = tracks[i].points[j];
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
        return "track " + std::to_string(i) + " point " + std::to_string(j) + " is not finite";
      }
    }
  }
  for (const NamedPoint& np : labels) {
    if (!std::isfinite(np.position.x) || !std::isfinite(np.position.y)) {
      return "label '" + np.name + "' position is not finite";
    }
  }
  return {};
}

Margins map_margins(double cell_size_m, bool has_tracks) {
  Margins m;
  m.left = cell_size_m > 0.0 ? 56.0 : 14.0;
  m.bottom = cell_size_m > 0.0 ? 40.0 : 12.0;
  if (has_tracks) m.bottom += 20.0;
  return m;
}

}  // namespace aquafel::render::detail
