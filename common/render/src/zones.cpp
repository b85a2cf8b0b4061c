// write_zones_png: zones coloured by priority (red = highest ... green = lowest), centres, legend.
#include <algorithm>
#include <cmath>

#include "draw.hpp"

namespace aquafel::render {
namespace {

using namespace detail;

constexpr Rgb kOutsideZones{0.80, 0.89, 0.97};
constexpr double kRow = 18.0;
constexpr double kSwatch = 13.0;

std::string check_zones(const ZoneFigure& f) {
  if (f.width <= 0 || f.height <= 0 || f.width > 10000 || f.height > 10000) {
    return "zone grid size " + std::to_string(f.width) + "x" + std::to_string(f.height) +
           " is not in 1..10000 cells per side";
  }
  const std::size_t cells = std::size_t(f.width) * std::size_t(f.height);
  if (f.zone_of_cell.size() != cells) {
    return "zone_of_cell.size() is " + std::to_string(f.zone_of_cell.size()) +
           " but width*height is " + std::to_string(cells) + " (" + std::to_string(f.width) + "x" +
           std::to_string(f.height) + ")";
  }
  if (f.cell_px < 1 || f.cell_px > 64) {
    return "cell_px " + std::to_string(f.cell_px) + " is not in 1..64";
  }
  if (double(std::max(f.width, f.height)) * f.cell_px > kMaxImageSide) return "map is too large";
  for (std::size_t i = 0; i < cells; ++i) {
    const int z = f.zone_of_cell[i];
    if (z < -2 || (z >= 0 && std::size_t(z) >= f.priority.size())) {
      return "zone_of_cell[" + std::to_string(i) + "] = " + std::to_string(z) +
             " is neither -2, -1 nor a zone index below priority.size() = " +
             std::to_string(f.priority.size());
    }
  }
  for (std::size_t k = 0; k < f.priority.size(); ++k) {
    if (!std::isfinite(f.priority[k])) return "priority of zone " + std::to_string(k) + " is not finite";
  }
  if (!f.centres.empty() && f.centres.size() != f.priority.size()) {
    return "centres.size() is " + std::to_string(f.centres.size()) + " but priority.size() is " +
           std::to_string(f.priority.size());
  }
  for (std::size_t k = 0; k < f.centres.size(); ++k) {
    if (!std::isfinite(f.centres[k].x) || !std::isfinite(f.centres[k].y)) {
      return "centre of zone " + std::to_string(k) + " is not finite";
    }
  }
  if (!std::isfinite(f.cell_size_m) || f.cell_size_m < 0.0) return "cell_size_m must be >= 0";
  return check_overlays(f.tracks, {});
}

std::vector<Rgb> zone_colours(const std::vector<double>& priority) {
  if (priority.empty()) return {};
  const auto [lo, hi] = std::minmax_element(priority.begin(), priority.end());
  std::vector<Rgb> out;
  for (double p : priority) out.push_back(priority_rgb(*hi > *lo ? (p - *lo) / (*hi - *lo) : 0.5));
  return out;
}

void swatch(cairo_t* cr, double x, double y, Rgb c) {
  cairo_rectangle(cr, x + 0.5, y + 0.5, kSwatch, kSwatch);
  set_rgb(cr, c);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
}

void draw_centres(cairo_t* cr, const MapGeometry& g, const std::vector<Vec2>& centres) {
  cairo_save(cr);
  for (std::size_t k = 0; k < centres.size(); ++k) {
    const double x = g.px(centres[k].x), y = g.py(centres[k].y);
    cairo_move_to(cr, x - 5.0, y - 5.0);
    cairo_line_to(cr, x + 5.0, y + 5.0);
    cairo_move_to(cr, x - 5.0, y + 5.0);
    cairo_line_to(cr, x + 5.0, y - 5.0);
    cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
    cairo_set_line_width(cr, 4.0);
    cairo_stroke_preserve(cr);
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    cairo_set_line_width(cr, 2.0);
    cairo_stroke(cr);
    draw_text(cr, std::to_string(k), x + 6.0, y - 5.0, kTickFont, true, Align::kLeft, true);
  }
  cairo_restore(cr);
}

}  // namespace

Status write_zones_png(const std::string& path, const ZoneFigure& fig) {
  const std::string problem = check_zones(fig);
  if (!problem.empty()) return Status::Invalid("render: " + problem + " for '" + path + "'");

  const Margins m = map_margins(fig.cell_size_m, !fig.tracks.empty());
  const MapGeometry g{m.left, kTitleHeight, fig.cell_px, fig.width, fig.height};
  const bool has_outside =
      std::find(fig.zone_of_cell.begin(), fig.zone_of_cell.end(), -1) != fig.zone_of_cell.end();
  std::vector<std::string> entries;
  for (std::size_t k = 0; k < fig.priority.size(); ++k) {
    entries.push_back("zone " + std::to_string(k) + " (priority " +
                      format_number(fig.priority[k], 3) + ")");
  }
  if (has_outside) entries.push_back("water outside zones");
  const double legend_x = g.x0 + g.width_px() + 18.0;
  double width = 0.0, height = 0.0, title_w = 0.0;
  {
    Canvas measure(1, 1);
    double text_w = 0.0;
    for (const auto& e : entries) text_w = std::max(text_w, text_width(measure.cr(), e, kTickFont, false));
    title_w = text_width(measure.cr(), fig.title, kTitleFont, true);
    width = std::ceil(std::max(legend_x + kSwatch + 8.0 + text_w + 12.0, title_w + 20.0));
    height = std::ceil(kTitleHeight +
                       std::max(g.height_px() + m.bottom, double(entries.size()) * kRow + 14.0));
  }
  if (width > kMaxImageSide || height > kMaxImageSide) {
    return Status::Invalid("render: zone figure is too large for '" + path + "'");
  }

  Canvas canvas(static_cast<int>(width), static_cast<int>(height));
  cairo_t* cr = canvas.cr();
  const std::vector<Rgb> colours = zone_colours(fig.priority);
  fill_cells(cr, g, [&](int x, int y) {
    const int z = fig.zone_of_cell[std::size_t(y) * std::size_t(fig.width) + x];
    if (z == -2) return kLand;
    if (z == -1) return kOutsideZones;
    return colours[std::size_t(z)];
  });
  draw_boundaries(cr, g, fig.zone_of_cell, kCoast, 1.0);
  draw_frame(cr, g);
  draw_axes_km(cr, g, fig.cell_size_m);
  draw_tracks(cr, g, fig.tracks);
  draw_centres(cr, g, fig.centres);
  if (!fig.tracks.empty()) {
    draw_track_key(cr, g.x0, g.y0 + g.height_px() + (fig.cell_size_m > 0.0 ? 52.0 : 18.0));
  }
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const double y = g.y0 + double(i) * kRow;
    swatch(cr, legend_x, y, i < colours.size() ? colours[i] : kOutsideZones);
    draw_text(cr, entries[i], legend_x + kSwatch + 8.0, y + 11.0, kTickFont, false, Align::kLeft);
  }
  double cx = g.x0 + g.width_px() / 2.0;
  if (cx - title_w / 2.0 < 6.0 || cx + title_w / 2.0 > width - 6.0) cx = width / 2.0;
  draw_text(cr, fig.title, cx, 22.0, kTitleFont, true, Align::kCentre);
  return canvas.write_png(path);
}

}  // namespace aquafel::render
