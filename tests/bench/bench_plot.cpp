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

namespace {
struct Row {
  std::string backend;
  double cells, samples, fit, mean, sd, refresh, rss;
};

struct Axes {
  double x0, y0, w, h;        // pixel box
  double lx0, lx1, ly0, ly1;  // log10 ranges
  double px(double v) const { return x0 + (std::log10(v) - lx0) / (lx1 - lx0) * w; }
  double py(double v) const { return y0 + h - (std::log10(v) - ly0) / (ly1 - ly0) * h; }
};

void text(cairo_t* c, double x, double y, const std::string& s, double size = 12) {
  cairo_set_font_size(c, size);
  cairo_move_to(c, x, y);
  cairo_show_text(c, s.c_str());
}

void frame(cairo_t* c, const Axes& a, const std::string& title, const std::string& ylabel) {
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
  for (int e = int(std::ceil(a.lx0)); e <= int(std::floor(a.lx1)); ++e)
    text(c, a.px(std::pow(10.0, e)) - 12, a.y0 + a.h + 16, "1e" + std::to_string(e));
  for (int e = int(std::ceil(a.ly0)); e <= int(std::floor(a.ly1)); ++e)
    text(c, a.x0 - 40, a.py(std::pow(10.0, e)) + 4, "1e" + std::to_string(e));
  text(c, a.x0, a.y0 - 10, title, 14);
  text(c, a.x0 + a.w / 2 - 40, a.y0 + a.h + 34, "water cells");
  text(c, a.x0 + 6, a.y0 + 16, ylabel);
}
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
  frame(c, t, "time per sampling event (solid) and per ML-II fit (dashed)", "seconds");
  frame(c, m, "peak RSS", "MB");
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
