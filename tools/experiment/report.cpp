#include "experiment/report.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "aquafel/io/gis.hpp"
#include "aquafel/render/figures.hpp"

namespace aquafel::tools {
namespace {
std::string fmt(double v, int digits = 5) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}
nlohmann::json stat_json(const Summary& s) {
  return {{"mean", s.mean}, {"pm", s.pm}, {"sd", s.sd}, {"n", s.n}, {"ci95", {s.ci_lo, s.ci_hi}}};
}
}  // namespace

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot write");
  f << text;
}

std::vector<PlannerStats> planner_stats(const std::vector<Planner>& planners,
                                        const std::vector<RunRecord>& records) {
  std::vector<PlannerStats> out;
  for (Planner p : planners) {
    std::vector<double> lake, peak, zones, zp, wall;
    for (const auto& r : records) {
      if (r.planner != p) continue;
      lake.push_back(r.metrics.mse_lake);
      peak.insert(peak.end(), r.metrics.peak_error.begin(), r.metrics.peak_error.end());
      zones.insert(zones.end(), r.metrics.mse_zones.begin(), r.metrics.mse_zones.end());
      zp.insert(zp.end(), r.metrics.mse_zones_paper_index.begin(),
                r.metrics.mse_zones_paper_index.end());
      wall.push_back(r.wall_s);
    }
    PlannerStats s{p, summarise(lake), summarise(peak), summarise(zones), summarise(zp),
                   summarise(wall), int(lake.size())};
    out.push_back(s);
  }
  return out;
}

void write_summary_json(const std::string& path, const ExperimentSpec& spec,
                        const std::vector<PlannerStats>& stats,
                        const std::vector<RunRecord>& records) {
  nlohmann::json j;
  j["profile"] = to_string(spec.profile);
  j["vehicles"] = spec.vehicles;
  j["exploration_km"] = spec.exploration_km;
  j["total_km"] = spec.total_km;
  j["parameters"] = spec.parameters;
  if (spec.single_parameter >= 0) j["single_parameter"] = spec.single_parameter;
  j["statistics"] =
      "pm = 1.96 * sample sd of individual values (paper convention); ci95 = Student-t 95% "
      "interval of the mean; peak_error and mse_zones pooled over ground-truth zones and runs";
  for (const auto& s : stats) {
    nlohmann::json pj;
    pj["mse_lake"] = stat_json(s.mse_lake);
    pj["peak_error"] = stat_json(s.peak_error);
    pj["mse_zones"] = stat_json(s.mse_zones);
    pj["mse_zones_paper_index"] = stat_json(s.mse_zones_paper_index);
    pj["wall_s"] = stat_json(s.wall_s);
    {  // moving pollution: |estimated - true drift| per zone, in cells per unit of mission clock
      std::vector<double> drift;
      for (const auto& r : records)
        if (r.planner == s.planner) drift.insert(drift.end(), r.metrics.drift_error.begin(), r.metrics.drift_error.end());
      if (!drift.empty()) pj["drift_error"] = stat_json(summarise(drift));
      std::vector<double> lake;
      for (const auto& r : records)
        if (r.planner == s.planner && r.metrics.drift_error_lake >= 0) lake.push_back(r.metrics.drift_error_lake);
      if (!lake.empty()) pj["drift_error_lake"] = stat_json(summarise(lake));
    }
    if (spec.parameters > 1 && spec.single_parameter < 0) {  // each parameter's map against its truth
      nlohmann::json per = nlohmann::json::array();
      for (int k = 0; k < spec.parameters; ++k) {
        std::vector<double> lake, peak, zones;
        for (const auto& r : records) {
          if (r.planner != s.planner || static_cast<int>(r.per_parameter.size()) <= k) continue;
          const RunMetrics& m = r.per_parameter[static_cast<std::size_t>(k)];
          lake.push_back(m.mse_lake);
          peak.insert(peak.end(), m.peak_error.begin(), m.peak_error.end());
          zones.insert(zones.end(), m.mse_zones.begin(), m.mse_zones.end());
        }
        per.push_back({{"name", "p" + std::to_string(k)}, {"mse_lake", stat_json(summarise(lake))},
                       {"peak_error", stat_json(summarise(peak))}, {"mse_zones", stat_json(summarise(zones))}});
      }
      pj["per_parameter"] = per;
    }
    nlohmann::json runs = nlohmann::json::array();
    for (const auto& r : records) {
      if (r.planner != s.planner) continue;
      nlohmann::json rj;
      rj["seed"] = r.seed;
      rj["run_seed"] = r.run_seed;
      rj["mse_lake"] = r.metrics.mse_lake;
      rj["peak_error"] = r.metrics.peak_error;
      rj["mse_zones"] = r.metrics.mse_zones;
      rj["mse_zones_paper_index"] = r.metrics.mse_zones_paper_index;
      rj["wall_s"] = r.wall_s;
      if (!r.per_parameter.empty()) {
        rj["per_parameter"] = nlohmann::json::array();
        for (const RunMetrics& m : r.per_parameter)
          rj["per_parameter"].push_back({{"mse_lake", m.mse_lake}, {"peak_error", m.peak_error}, {"mse_zones", m.mse_zones}});
      }
      if (!r.metrics.drift_error.empty()) {
        rj["drift_error"] = r.metrics.drift_error;
        rj["drift_error_lake"] = r.metrics.drift_error_lake;
        rj["drift_lake"] = {r.result.drift.x, r.result.drift.y};
        nlohmann::json evidence = nlohmann::json::array();  // federated: the zone nodes' (fuse_drift)
        for (const CurrentEvidence& e : r.result.current_evidence)
          evidence.push_back({{"zone", e.zone}, {"current", {e.current.x, e.current.y}}, {"gain", e.gain}});
        rj["current_evidence"] = evidence;
      }
      rj["samples"] = r.result.samples;
      rj["fits"] = r.result.fits;
      rj["iterations"] = r.result.iterations;
      rj["distances_km"] = nlohmann::json::array();
      for (double d : r.result.distances) rj["distances_km"].push_back(d / 10.0);
      if (!r.result.switch_distances.empty()) {
        rj["switch_samples"] = r.result.switch_samples;
        rj["switch_distances_km"] = nlohmann::json::array();
        for (double d : r.result.switch_distances) rj["switch_distances_km"].push_back(d / 10.0);
      }
      if (!r.result.plan.assignment.empty()) {
        rj["zones"] = r.result.plan.zones.size();
        rj["assignment"] = r.result.plan.assignment;
      }
      runs.push_back(rj);
    }
    pj["runs"] = runs;
    j["planners"][to_string(s.planner)] = pj;
  }
  write_text(path, j.dump(2) + "\n");
}

void write_runs_csv(const std::string& path, const std::vector<RunRecord>& records) {
  std::ostringstream o;
  o << "planner,seed,run_seed,exploration_km,mse_lake,peak_error_mean,mse_zones_mean,zones,samples,fits,"
       "iterations,wall_s\n";
  for (const auto& r : records) {
    auto mean = [](const std::vector<double>& v) {
      double s = 0;
      for (double x : v) s += x;
      return v.empty() ? 0.0 : s / double(v.size());
    };
    o << to_string(r.planner) << ',' << r.seed << ',' << r.run_seed << ',' << r.exploration_km << ','
      << r.metrics.mse_lake << ',' << mean(r.metrics.peak_error) << ','
      << mean(r.metrics.mse_zones) << ',' << r.metrics.mse_zones.size() << ',' << r.result.samples
      << ',' << r.result.fits << ',' << r.result.iterations << ',' << r.wall_s << '\n';
  }
  write_text(path, o.str());
}

std::string markdown_table(const ExperimentSpec& spec, const std::vector<PlannerStats>& stats) {
  std::ostringstream o;
  o << "Profile `" << to_string(spec.profile) << "`, " << spec.vehicles << " vehicles, "
    << spec.total_km << " km";
  if (spec.total_km > spec.exploration_km)
    o << " (AquaFeL: " << spec.exploration_km << " km exploration)";
  o << ". Value = mean ± 1.96·sd; zone metrics pooled over ground-truth zones and runs.\n\n";
  o << "| Path planner | MSE (Action Zones) | Error (Peaks) | MSE (Model of the Lake) | runs | time per run [s] |\n";
  o << "|---|---|---|---|---|---|\n";
  for (const auto& s : stats) {
    o << "| " << to_string(s.planner) << " | " << fmt(s.mse_zones.mean) << " ± "
      << fmt(s.mse_zones.pm) << " | " << fmt(s.peak_error.mean) << " ± " << fmt(s.peak_error.pm)
      << " | " << fmt(s.mse_lake.mean) << " ± " << fmt(s.mse_lake.pm) << " | " << s.runs << " | "
      << fmt(s.wall_s.mean, 4) << " |\n";
  }
  return o.str();
}

std::string sweep_table(const ExperimentSpec& spec, const std::vector<double>& exploration_km,
                        const std::vector<RunRecord>& records) {
  std::ostringstream o;
  o << "Lake MSE (mean ± 1.96·sd over runs) by exploration distance and distance travelled, "
    << spec.vehicles << " vehicles, profile `" << to_string(spec.profile) << "`.\n\n";
  o << "| Phase distance |";
  for (double c : spec.checkpoints_km) o << " MSE " << c << " km |";
  o << "\n|---|";
  for (std::size_t i = 0; i < spec.checkpoints_km.size(); ++i) o << "---|";
  o << "\n";
  for (double d : exploration_km) {
    o << "| Exploration " << d << " km / exploitation " << spec.total_km - d << " km |";
    for (std::size_t c = 0; c < spec.checkpoints_km.size(); ++c) {
      std::vector<double> v;
      for (const auto& r : records)
        if (r.exploration_km == d && c < r.result.checkpoints.size())
          v.push_back(r.result.checkpoints[c].mse_lake);
      const Summary s = summarise(v);
      o << " " << fmt(s.mean) << " ± " << fmt(s.pm) << " |";
    }
    o << "\n";
  }
  return o.str();
}

namespace {
render::Raster to_raster(const LakeMap& map, const std::vector<double>& water_values) {
  render::Raster r;
  r.width = map.width();
  r.height = map.height();
  r.values.assign(std::size_t(r.width) * r.height, NAN);
  for (int i = 0; i < map.num_water(); ++i) r.values[map.flat(map.water_cells()[i])] = water_values[i];
  return r;
}
void check(const Status& s) {
  if (!s.ok()) throw std::runtime_error(s.message);
}
}  // namespace

void write_run_figures(const std::string& dir, const std::string& stem, const LakeMap& map,
                       const GroundTruth& truth, const RunRecord& rec, bool with_truth, const std::string& parameter) {
  const std::string of = parameter.empty() ? "" : " of " + parameter;
  std::vector<render::Track> tracks;
  for (const auto& t : rec.result.tracks) tracks.push_back({t});
  const std::string name = to_string(rec.planner);
  if (with_truth) {
    render::FieldFigure f;
    f.title = parameter.empty() ? "Ground truth (seed " + std::to_string(rec.seed) + ")" : "Ground truth of " + parameter;
    f.colorbar_label = "normalised concentration";
    f.raster = to_raster(map, truth.on_water(map));
    f.vmin = 0.0;
    f.vmax = 1.0;
    f.labels = map.points();
    f.cell_size_m = map.cell_size_m();
    check(render::write_field_png(dir + "/" + stem + "truth.png", f));
  }
  render::FieldFigure m;
  m.title = name + ": estimated mean" + of;
  m.colorbar_label = "normalised concentration";
  m.raster = to_raster(map, rec.result.mean);
  m.vmin = 0.0;
  m.vmax = 1.0;
  m.cell_size_m = map.cell_size_m();
  check(render::write_field_png(dir + "/" + stem + name + "_mean.png", m));
  render::FieldFigure s;
  s.title = name + ": uncertainty" + of + " and trajectories";
  s.colorbar_label = "posterior std";
  s.colormap = render::Colormap::kMagma;
  s.raster = to_raster(map, rec.result.stddev);
  s.vmin = 0.0;
  s.tracks = tracks;
  s.cell_size_m = map.cell_size_m();
  check(render::write_field_png(dir + "/" + stem + name + "_std.png", s));
  const ZonePlan& plan = rec.result.plan;
  if (plan.zones.size() > 0) {
    render::ZoneFigure z;
    z.title = name + ": action zones (estimated)";
    z.width = map.width();
    z.height = map.height();
    z.zone_of_cell.assign(std::size_t(z.width) * z.height, -2);
    for (int i = 0; i < map.num_water(); ++i)
      z.zone_of_cell[map.flat(map.water_cells()[i])] = plan.zones.zone_of[i];
    z.priority = plan.zones.priority;
    for (int c : plan.zones.centre) {
      const Cell cc = map.water_cells()[c];
      z.centres.push_back(centre_of(cc));
    }
    z.tracks = tracks;
    z.cell_size_m = map.cell_size_m();
    check(render::write_zones_png(dir + "/" + stem + name + "_zones.png", z));
  }
}

void write_run_maps(const std::string& dir, const LakeMap& map, const RunRecord& rec) {
  std::filesystem::create_directories(dir);
  io::write_geotiff(dir + "/mean.tif", map, rec.result.mean, "mean");
  io::write_geotiff(dir + "/std.tif", map, rec.result.stddev, "std");
  if (rec.result.plan.zones.size() > 0) io::write_zones_geojson(dir + "/zones.geojson", map, rec.result.plan);
  io::write_tracks_geojson(dir + "/tracks.geojson", map, rec.result.tracks, rec.result.taken);
}

}  // namespace aquafel::tools
