/// PNG plot of the GP benchmark table (docs/benchmarks.md, issue 11), drawn with cairo:
///   aquafel_bench_plot TABLE.csv OUT.png
/// TABLE.csv: backend,cells,samples,fit_s,mean_s,std_s,refresh_s,rss_mb (one line per run; a
/// value < 0 = not measured). Left: time per sampling event vs water cells (log-log), one line
/// per backend and sample count (gmrf: refresh = refactorisation + mean + std; dense: mean + std);
/// dashed: one ML-II fit. Right: peak RSS vs water cells.
#include <cairo.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "plot_axes.hpp"

namespace {
struct Row {
  std::string backend;
  double cells, samples, fit, mean, sd, refresh, rss;
};
using aquafel::bench::Axes;
using aquafel::bench::text;
}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s TABLE.csv OUT.png\n", argv[0]);
    return 2;
  }
  std::ifstream in(argv[1]);
  std::string line;
  std::vector<Row> rows;
  for (bool header = true; std::getline(in, line); header = false) {
    if (header || line.empty()) continue;
    std::stringstream s(line);
    Row r;
    std::string f;
    std::getline(s, r.backend, ',');
    double* v[] = {&r.cells, &r.samples, &r.fit, &r.mean, &r.sd, &r.refresh, &r.rss};
    for (double* p : v) {
      std::getline(s, f, ',');
      *p = std::stod(f);
    }
    rows.push_back(r);
  }
  const int width = 1100, height = 480;
  cairo_surface_t* surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  cairo_t* c = cairo_create(surf);
  cairo_set_source_rgb(c, 1, 1, 1);
  cairo_paint(c);
  const Axes t{70, 40, 420, 360, 3.5, 6.3, -4, 3};
  const Axes m{620, 40, 420, 360, 3.5, 6.3, 1, 4};
  aquafel::bench::frame(c, t, "time per sampling event (solid) and per ML-II fit (dashed)", "water cells", "seconds");
  aquafel::bench::frame(c, m, "peak RSS", "water cells", "MB");
  // One series per (backend, samples): colour by samples, marker shape by backend.
  std::map<std::pair<std::string, double>, std::vector<Row>> series;
  for (const Row& r : rows) series[{r.backend, r.samples}].push_back(r);
  const double colours[3][3] = {{0.12, 0.47, 0.71}, {1.0, 0.5, 0.05}, {0.17, 0.63, 0.17}};
  int legend = 0;
  for (const auto& [key, rs] : series) {
    const int ci = key.second < 500 ? 0 : key.second < 5000 ? 1 : 2;
    cairo_set_source_rgb(c, colours[ci][0], colours[ci][1], colours[ci][2]);
    const bool gmrf = key.first == "gmrf";
    auto draw = [&](const Axes& a, auto value, bool dashed) {
      const double dash[] = {5.0, 4.0};
      cairo_set_dash(c, dash, dashed ? 2 : 0, 0);
      cairo_set_line_width(c, gmrf ? 2.2 : 1.2);
      bool first = true;
      for (const Row& r : rs) {
        const double y = value(r);
        if (!(y > 0)) continue;
        if (first) cairo_move_to(c, a.px(r.cells), a.py(y));
        else cairo_line_to(c, a.px(r.cells), a.py(y));
        first = false;
      }
      cairo_stroke(c);
      cairo_set_dash(c, dash, 0, 0);
      for (const Row& r : rs) {
        const double y = value(r);
        if (!(y > 0)) continue;
        if (gmrf) cairo_arc(c, a.px(r.cells), a.py(y), 3.5, 0, 2 * M_PI);
        else cairo_rectangle(c, a.px(r.cells) - 3.5, a.py(y) - 3.5, 7, 7);
        cairo_fill(c);
      }
    };
    draw(t, [](const Row& r) { return r.refresh; }, false);
    draw(t, [](const Row& r) { return r.fit; }, true);
    draw(m, [](const Row& r) { return r.rss; }, false);
    std::ostringstream l;
    l << key.first << ", " << int(key.second) << " samples";
    text(c, 70 + 200 * (legend % 5), 466 + 14 * (legend / 5), (gmrf ? "o " : "[] ") + l.str());
    ++legend;
  }
  cairo_surface_write_to_png(surf, argv[2]);
  cairo_destroy(c);
  cairo_surface_destroy(surf);
  std::printf("wrote %s (%zu rows)\n", argv[2], rows.size());
  return 0;
}
