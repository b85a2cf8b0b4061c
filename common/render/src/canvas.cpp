// cairo image surface wrapper and text helpers (cairo "toy" text API, "sans" face).
#include <cmath>

#include "draw.hpp"

namespace aquafel::render::detail {

Canvas::Canvas(int width, int height) {
  surface_ = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
  cr_ = cairo_create(surface_);
  cairo_set_source_rgb(cr_, 1.0, 1.0, 1.0);
  cairo_paint(cr_);
  cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr_, CAIRO_LINE_CAP_ROUND);
}

Canvas::~Canvas() {
  cairo_destroy(cr_);
  cairo_surface_destroy(surface_);
}

std::string Canvas::error() const {
  const cairo_status_t s = cairo_surface_status(surface_);
  if (s != CAIRO_STATUS_SUCCESS) return cairo_status_to_string(s);
  const cairo_status_t c = cairo_status(cr_);
  if (c != CAIRO_STATUS_SUCCESS) return cairo_status_to_string(c);
  return {};
}

Status Canvas::write_png(const std::string& path) const {
  const std::string drawing = error();
  if (!drawing.empty()) {
    return Status::Invalid("render: drawing failed (" + drawing + ") for '" + path + "'");
  }
  cairo_surface_flush(surface_);
  const cairo_status_t s = cairo_surface_write_to_png(surface_, path.c_str());
  if (s != CAIRO_STATUS_SUCCESS) {
    return Status::Invalid("render: cannot write PNG file '" + path + "' (" +
                           cairo_status_to_string(s) + ")");
  }
  return Status::Ok();
}

void set_rgb(cairo_t* cr, Rgb c) { cairo_set_source_rgb(cr, c.r, c.g, c.b); }

void set_font(cairo_t* cr, double size, bool bold) {
  cairo_select_font_face(cr, "sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

double text_width(cairo_t* cr, const std::string& text, double size, bool bold) {
  if (text.empty()) return 0.0;
  set_font(cr, size, bold);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, text.c_str(), &ext);
  return ext.x_advance;
}

void draw_text(cairo_t* cr, const std::string& text, double x, double y, double size, bool bold,
               Align align, bool halo) {
  if (text.empty()) return;
  const double w = text_width(cr, text, size, bold);  // also selects the font
  double left = x;
  if (align == Align::kCentre) left = x - w / 2.0;
  if (align == Align::kRight) left = x - w;
  cairo_save(cr);
  cairo_move_to(cr, std::round(left), std::round(y));
  if (halo) {
    cairo_text_path(cr, text.c_str());
    cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.85);
    cairo_set_line_width(cr, 3.0);
    cairo_stroke_preserve(cr);
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    cairo_fill(cr);
  } else {
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    cairo_show_text(cr, text.c_str());
  }
  cairo_restore(cr);
}

void draw_text_vertical(cairo_t* cr, const std::string& text, double x, double y, double size) {
  if (text.empty()) return;
  const double w = text_width(cr, text, size, false);
  cairo_save(cr);
  cairo_translate(cr, std::round(x), std::round(y));
  cairo_rotate(cr, -M_PI / 2.0);
  cairo_move_to(cr, -w / 2.0, 0.0);
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  cairo_show_text(cr, text.c_str());
  cairo_restore(cr);
}

}  // namespace aquafel::render::detail
