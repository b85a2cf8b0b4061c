#pragma once
/// Results of experiments: summary.json, runs.csv, the paper-layout Markdown table, the sweep
/// table, and figures.
#include <string>
#include <vector>

#include "aquafel/eval/statistics.hpp"
#include "experiment/experiment.hpp"

namespace aquafel::tools {

/// Per-planner statistics: mse_lake over runs, peak_error and mse_zones pooled over zones x runs.
struct PlannerStats {
  Planner planner;
  Summary mse_lake, peak_error, mse_zones, mse_zones_paper_index, wall_s;
  int runs = 0;
};
std::vector<PlannerStats> planner_stats(const std::vector<Planner>& planners,
                                        const std::vector<RunRecord>& records);

void write_summary_json(const std::string& path, const ExperimentSpec& spec,
                        const std::vector<PlannerStats>& stats,
                        const std::vector<RunRecord>& records);
void write_runs_csv(const std::string& path, const std::vector<RunRecord>& records);
/// The Markdown table in the paper's layout (Table mseall) plus run time; also returned.
std::string markdown_table(const ExperimentSpec& spec, const std::vector<PlannerStats>& stats);
/// Paper Table d4v layout: one block per exploration distance, mean ± (1.96 sd) per checkpoint.
std::string sweep_table(const ExperimentSpec& spec, const std::vector<double>& exploration_km,
                        const std::vector<RunRecord>& records);

/// truth.png, <planner>_mean.png, <planner>_std.png (with trajectories), <planner>_zones.png.
/// `parameter`: the water parameter the maps are of (several parameters; in the titles).
void write_run_figures(const std::string& dir, const std::string& stem, const LakeMap& map,
                       const GroundTruth& truth, const RunRecord& rec, bool with_truth,
                       const std::string& parameter = "");

/// GIS files of a run in `dir` (created): mean.tif and std.tif (float32 GeoTIFF, nodata outside
/// the water, the map's georeference), zones.geojson (AquaFeL: the action zones with their
/// priorities) and tracks.geojson (trajectories, sample points and values). See io/gis.hpp.
void write_run_maps(const std::string& dir, const LakeMap& map, const RunRecord& rec);

void write_text(const std::string& path, const std::string& text);

}  // namespace aquafel::tools
