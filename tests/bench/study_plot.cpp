/// PNG plot of the federated/centralized trade-off study (tools/tradeoff_study.py, issue 10):
///   aquafel_study_plot study.csv OUT.png
/// Columns: one panel per exploitation length; top row the payload at the server link (what
/// its readers took plus what its writers sent), bottom row the server host's wire bytes (tx +
/// rx), both against the fleet size, log-log. Colour = mode, line style = sample payload. A
/// ring marks every point where federated costs the server less than centralized (the same
/// fleet, payload and length): the crossover.
#include <cairo.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "plot_axes.hpp"

namespace {
using aquafel::bench::Axes;
using aquafel::bench::text;

struct Row {
  int fleet = 0, payload = 0, km = 0;
  std::string payload_name, mode;
  bool ok = false;
  double server_payload = 0, server_wire = 0;
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream s(line);
  for (std::string x; std::getline(s, x, ',');) f.push_back(x);
  if (!line.empty() && line.back() == ',') f.emplace_back();
  return f;
}

double number(const std::string& s) { return s.empty() ? 0.0 : std::stod(s); }
}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s study.csv OUT.png\n", argv[0]);
    return 2;
  }
  std::ifstream in(argv[1]);
  if (!in) {
    std::fprintf(stderr, "%s: cannot read %s\n", argv[0], argv[1]);
    return 1;
  }
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> head = split(line);
  auto col = [&head](const std::string& name) {
    const auto it = std::find(head.begin(), head.end(), name);
    if (it == head.end()) throw std::runtime_error("study.csv has no column '" + name + "'");
    return std::size_t(it - head.begin());
  };
  std::vector<Row> rows;
  try {
    const std::size_t fleet = col("fleet"), payload = col("payload_bytes"), name = col("payload"),
                      km = col("exploitation_km"), mode = col("mode"), ok = col("ok"), pin = col("server_payload_in"),
                      pout = col("server_payload_out"), wtx = col("server_wire_tx"), wrx = col("server_wire_rx");
    while (std::getline(in, line)) {
      if (line.empty()) continue;
      const auto f = split(line);
      if (f.size() < head.size()) throw std::runtime_error("short line: " + line);
      Row r;
      r.fleet = int(number(f[fleet]));
      r.payload = int(number(f[payload]));
      r.payload_name = f[name];
      r.km = int(number(f[km]));
      r.mode = f[mode];
      r.ok = f[ok] == "1";
      r.server_payload = number(f[pin]) + number(f[pout]);
      r.server_wire = number(f[wtx]) + number(f[wrx]);
      if (r.ok) rows.push_back(r);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s: %s\n", argv[0], argv[1], e.what());
    return 1;
  }
  if (rows.empty()) {
    std::fprintf(stderr, "%s: %s has no completed run\n", argv[0], argv[1]);
    return 1;
  }
  std::set<int> lengths, fleets, payloads;
  double lo = 1e300, hi = 0;
  for (const Row& r : rows) {
    lengths.insert(r.km);
    fleets.insert(r.fleet);
    payloads.insert(r.payload);
    lo = std::min({lo, r.server_payload, r.server_wire});
    hi = std::max({hi, r.server_payload, r.server_wire});
  }
  const double ly0 = std::floor(std::log10(std::max(lo, 1.0) / 1000.0)), ly1 = std::ceil(std::log10(hi / 1000.0));
  const double lx0 = std::log10(*fleets.begin()) - 0.1, lx1 = std::log10(*fleets.rbegin()) + 0.1;
  const std::vector<double> xticks(fleets.begin(), fleets.end());
  const int panel_w = 430, panel_h = 270, cols = int(lengths.size());
  const int width = std::max(700, 90 + cols * (panel_w + 80)), height = 2 * (panel_h + 80) + 100;
  cairo_surface_t* surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  cairo_t* c = cairo_create(surf);
  cairo_set_source_rgb(c, 1, 1, 1);
  cairo_paint(c);
  const std::map<std::string, std::tuple<double, double, double>> colour = {{"federated", {0.12, 0.47, 0.71}},
                                                                           {"centralized", {1.0, 0.5, 0.05}}};
  std::map<std::tuple<int, int, int, std::string>, const Row*> at;
  for (const Row& r : rows) at[{r.fleet, r.payload, r.km, r.mode}] = &r;
  int column = 0;
  for (int km : lengths) {
    for (int kind = 0; kind < 2; ++kind) {
      const Axes a{80.0 + column * (panel_w + 80), 50.0 + kind * (panel_h + 80), double(panel_w), double(panel_h),
                   lx0, lx1, ly0, ly1};
      aquafel::bench::frame(c, a,
                            std::string(kind == 0 ? "payload" : "wire") + " at the server link, " + std::to_string(km) +
                                " km of exploitation",
                            "fleet (ASVs)", "KB", xticks);
      int style = 0;
      for (int payload : payloads) {
        const double dashes[3][2] = {{1, 0}, {7, 4}, {2, 3}};
        for (const auto& [mode, rgb] : colour) {
          cairo_set_source_rgb(c, std::get<0>(rgb), std::get<1>(rgb), std::get<2>(rgb));
          cairo_set_dash(c, dashes[style % 3], style % 3 == 0 ? 0 : 2, 0);
          cairo_set_line_width(c, 2.0);
          bool first = true;
          for (int fleet : fleets) {
            const auto it = at.find({fleet, payload, km, mode});
            if (it == at.end()) continue;
            const double v = (kind == 0 ? it->second->server_payload : it->second->server_wire) / 1000.0;
            if (first) cairo_move_to(c, a.px(fleet), a.py(v));
            else cairo_line_to(c, a.px(fleet), a.py(v));
            first = false;
          }
          cairo_stroke(c);
          cairo_set_dash(c, nullptr, 0, 0);
          for (int fleet : fleets) {
            const auto it = at.find({fleet, payload, km, mode});
            if (it == at.end()) continue;
            const double v = (kind == 0 ? it->second->server_payload : it->second->server_wire) / 1000.0;
            cairo_new_sub_path(c);
            cairo_arc(c, a.px(fleet), a.py(v), 3.0, 0, 2 * M_PI);
            cairo_fill(c);
            // The crossover: federated below its centralized twin.
            const auto twin = at.find({fleet, payload, km, "centralized"});
            if (mode == "federated" && twin != at.end()) {
              const double tv = kind == 0 ? twin->second->server_payload : twin->second->server_wire;
              if (v * 1000.0 < tv) {
                cairo_set_source_rgb(c, 0.1, 0.6, 0.1);
                cairo_set_line_width(c, 2.0);
                cairo_new_sub_path(c);
                cairo_arc(c, a.px(fleet), a.py(v), 8.0, 0, 2 * M_PI);
                cairo_stroke(c);
                cairo_set_source_rgb(c, std::get<0>(rgb), std::get<1>(rgb), std::get<2>(rgb));
              }
            }
          }
        }
        ++style;
      }
    }
    ++column;
  }
  // Legend.
  double lx = 80;
  const double ly = height - 50;
  for (const auto& [mode, rgb] : colour) {
    cairo_set_source_rgb(c, std::get<0>(rgb), std::get<1>(rgb), std::get<2>(rgb));
    cairo_rectangle(c, lx, ly - 9, 18, 10);
    cairo_fill(c);
    cairo_set_source_rgb(c, 0, 0, 0);
    text(c, lx + 24, ly, mode);
    lx += 130;
  }
  const char* styles[3] = {"solid", "dashed", "dotted"};
  int style = 0;
  for (int payload : payloads) {
    std::string name;
    for (const Row& r : rows)
      if (r.payload == payload) name = r.payload_name;
    text(c, lx, ly, std::string(styles[style % 3]) + ": " + name);
    lx += 150;
    ++style;
  }
  cairo_set_source_rgb(c, 0.1, 0.6, 0.1);
  cairo_new_sub_path(c);
  cairo_arc(c, 88, ly + 20, 8.0, 0, 2 * M_PI);
  cairo_stroke(c);
  cairo_set_source_rgb(c, 0, 0, 0);
  text(c, 102, ly + 24, "federated costs the server less than centralized (same fleet, payload and length)");
  cairo_surface_write_to_png(surf, argv[2]);
  cairo_destroy(c);
  cairo_surface_destroy(surf);
  std::printf("wrote %s (%zu runs)\n", argv[2], rows.size());
  return 0;
}
