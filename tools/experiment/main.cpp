/// aquafel-experiment: planners x ground truths for one fleet size, in one process.

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>

#include "aquafel/core/capacity.hpp"
#include "experiment/experiment.hpp"
#include "experiment/options.hpp"
#include "experiment/progress.hpp"
#include "experiment/report.hpp"

#ifndef AQUAFEL_DEFAULT_MAP
#define AQUAFEL_DEFAULT_MAP "scenarios/maps/ypacarai.geojson"
#endif

namespace {
using namespace aquafel;

/// Refuses, before any run, a mission that is invalid or beyond the dense GP's capacity (a worker
/// thread must not find out, nor run for hours).
void check_missions(const std::string& map_path, const LakeMap& map,
                    const tools::ExperimentSpec& spec, const std::vector<Planner>& planners,
                    const std::vector<double>& exploration_km) {
  for (Planner p : planners)
    for (double e : exploration_km) {
      const MissionConfig m = tools::mission_for(spec, p, 1, e, map);
      std::string problem = join_problems(m.validate());
      if (problem.empty()) problem = dense_gp_capacity_problem(map.num_water(), m);
      if (!problem.empty())
        throw std::runtime_error(map_path + ": " + to_string(p) + ": " + problem);
    }
}
}  // namespace

int main(int argc, char** argv) {
  tools::ExperimentOptions opt;
  opt.map_path = AQUAFEL_DEFAULT_MAP;
  if (const auto parsed = tools::parse_experiment_options(argc, argv, &opt, std::cout, std::cerr); !parsed.proceed)
    return parsed.exit_code;
  std::string map_path = opt.map_path;
  const std::string &truths_path = opt.truths_path, &out = opt.out;
  int generate = opt.generate;
  tools::ExperimentSpec spec;
  spec.planners = opt.planners;
  spec.profile = opt.profile;
  spec.vehicles = opt.vehicles;
  spec.exploration_km = opt.exploration_km;
  spec.total_km = opt.total_km;
  spec.threads = opt.threads;
  spec.repeats = opt.repeats;
  spec.overrides = opt.overrides;
  const bool sweep = opt.sweep, figures = opt.figures, quiet = opt.quiet;
  try {
    if (map_path == AQUAFEL_DEFAULT_MAP && !std::filesystem::exists(map_path)) {
      // Installed binary: the bundled map sits in ../share/aquafel next to bin/.
      const auto installed = std::filesystem::read_symlink("/proc/self/exe").parent_path() / ".." /
                             "share/aquafel/scenarios/maps/ypacarai.geojson";
      if (std::filesystem::exists(installed)) map_path = installed.string();
    }
    const LakeMap map = io::load_map(map_path, opt.cell_size_m);
    spec.drift = drift_velocity(opt.drift_speed_mps, opt.drift_heading_deg, opt.boat_speed_mps);
    spec.parameters = opt.parameters;
    spec.single_parameter = opt.single_parameter;
    if (!truths_path.empty()) {
      spec.truths = io::load_truths_jsonl(truths_path);
    } else {
      if (generate <= 0) generate = 10;
      for (int k = 0; k < generate; ++k) {
        TruthGeneratorConfig g;
        g.vehicles = spec.vehicles;
        g.seed = opt.seed + std::uint64_t(k);
        io::TruthRecord r;
        r.vehicles = spec.vehicles;
        r.seed = g.seed;
        r.peaks = generate_peaks(map, g);
        spec.truths.push_back(r);
      }
    }
    int usable = 0;
    for (const auto& t : spec.truths) usable += t.vehicles == spec.vehicles;
    if (usable == 0)
      throw std::runtime_error("no ground truth for " + std::to_string(spec.vehicles) +
                               " vehicles in " + truths_path);
    if (usable < spec.parameters)
      throw std::runtime_error("--parameters " + std::to_string(spec.parameters) + " needs as many ground truths for " +
                               std::to_string(spec.vehicles) + " vehicles; there are " + std::to_string(usable));
    std::filesystem::create_directories(out);
    tools::Progress bar(stderr, !quiet);  // a terminal only: CI logs and pipes stay clean
    std::function<void(int, int, const std::string&)> progress;
    if (bar.drawing()) progress = [&bar](int done, int total, const std::string& label) { bar.update(done, total, label); };
    const auto t0 = std::chrono::steady_clock::now();
    if (sweep) {
      Planner p = Planner::kAquafelFederated;
      for (Planner q : spec.planners)
        if (q == Planner::kAquafelCentralized || q == Planner::kAquafelFederated) {
          p = q;
          break;
        }
      spec.total_km = 30.0;
      spec.checkpoints_km = {5, 10, 15, 20, 25, 30};
      const std::vector<double> expl{5, 10, 15, 20, 25};
      check_missions(map_path, map, spec, {p}, expl);
      const auto recs = tools::run_sweep(map, spec, p, expl, progress);
      const std::string table = tools::sweep_table(spec, expl, recs);
      tools::write_text(out + "/sweep.md", table);
      tools::write_runs_csv(out + "/sweep_runs.csv", recs);
      std::cout << table;
    } else {
      check_missions(map_path, map, spec, spec.planners, {spec.exploration_km});
      const auto recs = tools::run_experiment(map, spec, progress);
      const auto stats = tools::planner_stats(spec.planners, recs);
      tools::write_summary_json(out + "/summary.json", spec, stats, recs);
      tools::write_runs_csv(out + "/runs.csv", recs);
      const std::string table = tools::markdown_table(spec, stats);
      tools::write_text(out + "/table.md", table);
      std::cout << table;
      if (figures) {
        std::filesystem::create_directories(out + "/figures");
        bool first = true;
        for (const auto& r : recs) {
          if (r.seed != recs.front().seed) continue;
          for (const auto& t : spec.truths)
            if (t.seed == r.seed && t.vehicles == spec.vehicles) {
              tools::write_run_figures(out + "/figures", "", map,
                                       tools::parameter_truths(map, spec, t).at(std::max(0, spec.single_parameter)), r, first);
              first = false;
              break;
            }
        }
      }
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "\nwall time " << wall << " s; results in " << out << "\n";
  } catch (const std::exception& e) {
    std::fprintf(stderr, "aquafel-experiment: %s\n", e.what());
    return 1;
  }
  return 0;
}
