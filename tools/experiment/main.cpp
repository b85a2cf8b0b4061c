/// aquafel-experiment: planners x ground truths for one fleet size, in one process.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>

#include "aquafel/core/capacity.hpp"
#include "experiment/experiment.hpp"
#include "experiment/report.hpp"

#ifndef AQUAFEL_DEFAULT_MAP
#define AQUAFEL_DEFAULT_MAP "scenarios/maps/ypacarai.geojson"
#endif

namespace {
using namespace aquafel;

const char* kHelp = R"(aquafel-experiment - run path planners on many ground truths in one process

Usage:
  aquafel-experiment --out DIR [options]

Inputs:
  --map PATH           lake map: occupancy CSV (1 = water, line = row from the top) or GeoJSON
                       outline (default: the bundled Ypacarai outline, )" AQUAFEL_DEFAULT_MAP R"()
  --cell-size M        cell size in metres for the map (default 100)
  --truths PATH        ground truths, JSON lines {"vehicles","seed","peaks":[{"x","y","c"}]};
                       the runs use the lines whose "vehicles" equals --vehicles
  --generate N         instead of --truths: N seeded ground truths from the paper's rules
                       (peaks near the map's named inlets), seeds --seed .. --seed+N-1
  --seed S             first seed for --generate (default 1000001)

What to run:
  --vehicles N         fleet size (default 4)
  --planner NAME       repeatable; lawnmower, classic_pso, egpso_explore, egpso_exploit,
                       epsilon_greedy, aquafel_federated, aquafel_centralized, or all (default all)
  --profile NAME       reference (authors' code), paper (paper's text) or improved (default
                       reference); see docs/profiles.md
  --exploration-km X   AquaFeL exploration distance (default 10)
  --total-km X         distance budget per vehicle, phases included (default 20)
  --sweep              run the exploration/exploitation sweep of the paper's Table d4v instead:
                       AquaFeL (first --planner of the two AquaFeL ones, default federated) with
                       exploration 5..30 km by 5, total 30 km, lake MSE at 5..30 km
  --set KEY=VALUE      override a mission parameter after the profile (repeatable): lambda,
                       fusion (replace|bcm|rbcm), zone_models_whole_lake, zone_memory, fleet_stream,
                       safe_targets, spread_targets, target_separation, projection
                       (row_shift|nearest_safe), margin, check_interval, stuck_leader_stop,
                       clip_to_budget, vmax, inertia, c4, length_scale_max, backend
                       (dense|gmrf: the learners' model), model_encoding (f32|f16|q8|q8-delta|f64,
                       +deflate for zlib: the zone models' wire encoding) (0/1 for switches)
  --threads N          worker threads (default 2)
  --repeats K          runs per ground truth with different vehicle random streams (default 1;
                       run k uses mission seed = truth seed + 1000003 k)

Output (in --out DIR, created):
  summary.json         per planner: mse_lake, peak_error, mse_zones {mean, pm, ci95} and runs
  runs.csv, table.md   every run; the paper-layout table (also printed)
  sweep.md, sweep.json with --sweep
  figures/*.png        with --figures: truth, mean, std + trajectories, zones for the first truth
  --figures            write the figures
  --quiet              no progress bar
  -h, --help           this text
)";

[[noreturn]] void usage_error(const std::string& msg) {
  std::fprintf(stderr, "aquafel-experiment: %s (see --help)\n", msg.c_str());
  std::exit(2);
}

void progress_bar(int done, int total, const std::string& label) {
  if (!isatty(STDERR_FILENO)) return;
  const int width = 30;
  const int fill = total ? done * width / total : width;
  std::fprintf(stderr, "\r[%.*s%*s] %d/%d %-32s", fill, "##############################",
               width - fill, "", done, total, label.c_str());
  if (done == total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}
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
  std::string map_path = AQUAFEL_DEFAULT_MAP, truths_path, out;
  double cell = 100.0;
  int generate = 0;
  std::uint64_t seed = 1000001;
  tools::ExperimentSpec spec;
  bool sweep = false, figures = false, quiet = false;
  std::vector<std::string> planner_names;
  std::vector<std::pair<std::string, std::string>> overrides;
  auto value = [&](int& i) -> std::string {
    if (i + 1 >= argc) usage_error(std::string(argv[i]) + " needs a value");
    return argv[++i];
  };
  auto number = [&](int& i) -> double {
    const std::string s = value(i);
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end) usage_error(std::string(argv[i - 1]) + ": '" + s + "' is not a number");
    return v;
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      std::fputs(kHelp, stdout);
      return 0;
    } else if (a == "--map") map_path = value(i);
    else if (a == "--cell-size") cell = number(i);
    else if (a == "--truths") truths_path = value(i);
    else if (a == "--generate") generate = int(number(i));
    else if (a == "--seed") seed = std::uint64_t(number(i));
    else if (a == "--vehicles") spec.vehicles = int(number(i));
    else if (a == "--planner") planner_names.push_back(value(i));
    else if (a == "--profile") {
      const std::string p = value(i);
      if (!parse_profile(p, &spec.profile)) usage_error("unknown profile '" + p + "'");
    } else if (a == "--exploration-km") spec.exploration_km = number(i);
    else if (a == "--total-km") spec.total_km = number(i);
    else if (a == "--threads") spec.threads = int(number(i));
    else if (a == "--repeats") spec.repeats = int(number(i));
    else if (a == "--out") out = value(i);
    else if (a == "--set") {
      const std::string kv = value(i);
      const auto eq = kv.find('=');
      if (eq == std::string::npos) usage_error("--set needs KEY=VALUE, got '" + kv + "'");
      overrides.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    } else if (a == "--sweep") sweep = true;
    else if (a == "--figures") figures = true;
    else if (a == "--quiet") quiet = true;
    else usage_error("unknown option '" + a + "'");
  }
  if (out.empty()) usage_error("--out DIR is required");
  if (spec.vehicles < 1) usage_error("--vehicles must be >= 1");
  if (spec.repeats < 1) usage_error("--repeats must be >= 1");
  if (planner_names.empty()) planner_names.push_back("all");
  for (const auto& [k, v] : overrides) {
    MissionConfig probe;
    std::string err = tools::apply_override(probe, k, v);
    if (!err.empty()) usage_error(err);
  }
  if (!overrides.empty())
    spec.customise = [overrides](MissionConfig& m) {
      for (const auto& [k, v] : overrides) tools::apply_override(m, k, v);
    };
  for (const auto& n : planner_names) {
    if (n == "all") {
      for (Planner p : all_planners()) spec.planners.push_back(p);
      continue;
    }
    Planner p;
    if (!parse_planner(n, &p)) usage_error("unknown planner '" + n + "'");
    spec.planners.push_back(p);
  }
  try {
    if (map_path == AQUAFEL_DEFAULT_MAP && !std::filesystem::exists(map_path)) {
      // Installed binary: the bundled map sits in ../share/aquafel next to bin/.
      const auto installed = std::filesystem::read_symlink("/proc/self/exe").parent_path() / ".." /
                             "share/aquafel/scenarios/maps/ypacarai.geojson";
      if (std::filesystem::exists(installed)) map_path = installed.string();
    }
    const LakeMap map = io::load_map(map_path, cell);
    if (!truths_path.empty()) {
      spec.truths = io::load_truths_jsonl(truths_path);
    } else {
      if (generate <= 0) generate = 10;
      for (int k = 0; k < generate; ++k) {
        TruthGeneratorConfig g;
        g.vehicles = spec.vehicles;
        g.seed = seed + std::uint64_t(k);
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
    std::filesystem::create_directories(out);
    auto progress = quiet ? std::function<void(int, int, const std::string&)>() : progress_bar;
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
              tools::write_run_figures(out + "/figures", "", map, shekel_truth(map, t.peaks), r, first);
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
