#pragma once
/// Log-log chart frames for the benchmark plots (cairo): aquafel_bench_plot, aquafel_study_plot.
#include <cairo.h>

#include <cmath>
#include <string>
#include <vector>

namespace aquafel::bench {

struct Axes {
  double x0, y0, w, h;        // pixel box
  double lx0, lx1, ly0, ly1;  // log10 ranges
  double px(double v) const { return x0 + (std::log10(v) - lx0) / (lx1 - lx0) * w; }
  double py(double v) const { return y0 + h - (std::log10(v) - ly0) / (ly1 - ly0) * h; }
};

inline void text(cairo_t* c, double x, double y, const std::string& s, double size = 12) {
  cairo_set_font_size(c, size);
  cairo_move_to(c, x, y);
  cairo_show_text(c, s.c_str());
}

/// Grid at the y decades, the box, tick labels (x: at `xticks`, or the decades when empty),
/// the title above and the axis labels.
inline void frame(cairo_t* c, const Axes& a, const std::string& title, const std::string& xlabel,
                  const std::string& ylabel, const std::vector<double>& xticks = {}) {
  cairo_set_source_rgb(c, 0.85, 0.85, 0.85);
  cairo_set_line_width(c, 1);
  for (int e = int(std::ceil(a.ly0)); e <= int(std::floor(a.ly1)); ++e) {
    cairo_move_to(c, a.x0, a.py(std::pow(10.0, e)));
    cairo_line_to(c, a.x0 + a.w, a.py(std::pow(10.0, e)));
  }
  cairo_stroke(c);
  cairo_set_source_rgb(c, 0, 0, 0);
  cairo_rectangle(c, a.x0, a.y0, a.w, a.h);
  cairo_stroke(c);
  if (xticks.empty()) {
    for (int e = int(std::ceil(a.lx0)); e <= int(std::floor(a.lx1)); ++e)
      text(c, a.px(std::pow(10.0, e)) - 12, a.y0 + a.h + 16, "1e" + std::to_string(e));
  } else {
    for (double x : xticks) text(c, a.px(x) - 6, a.y0 + a.h + 16, std::to_string(int(std::lround(x))));
  }
  for (int e = int(std::ceil(a.ly0)); e <= int(std::floor(a.ly1)); ++e)
    text(c, a.x0 - 40, a.py(std::pow(10.0, e)) + 4, "1e" + std::to_string(e));
  text(c, a.x0, a.y0 - 10, title, 14);
  text(c, a.x0 + a.w / 2 - 40, a.y0 + a.h + 34, xlabel);
  text(c, a.x0 + 6, a.y0 + 16, ylabel);
}

}  // namespace aquafel::bench
