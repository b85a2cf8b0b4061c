#include "experiment/options.hpp"

#include <cmath>

#include "aquafel/cli/cli.hpp"
#include "aquafel/io/mission_params.hpp"
#include "experiment/experiment.hpp"

namespace aquafel::tools {
namespace {
const char* kDescription = R"(aquafel-experiment - run path planners on many ground truths in one process

Output (in --out DIR, created): summary.json (per planner: mse_lake, peak_error, mse_zones
{mean, pm, ci95} and runs), runs.csv and table.md (every run; the paper-layout table, also
printed), sweep.md and sweep.json with --sweep, figures/*.png with --figures (truth, mean,
std + trajectories, zones for the first truth).)";
}  // namespace

cli::Outcome parse_experiment_options(int argc, const char* const* argv, ExperimentOptions* out,
                                      std::ostream& out_stream, std::ostream& err_stream) {
  ExperimentOptions o = *out;
  CLI::App app(kDescription, "aquafel-experiment");
  cli::setup(app, 22);
  app.footer("Exit status: 0 ok, 1 error (message on stderr), 2 bad usage.");
  std::vector<std::string> planner_names, sets;
  std::string profile = "reference";
  app.add_option("--map", o.map_path,
                 "lake map: occupancy CSV (1 = water, line = row from the top) or GeoJSON outline (default: "
                 "the bundled Ypacarai outline, " + o.map_path + ")")
      ->type_name("PATH");
  app.add_option("--cell-size", o.cell_size_m, "cell size in metres for the map (default 100)")
      ->check(CLI::Range(1.0, 100000.0))
      ->type_name("M");
  app.add_option("--truths", o.truths_path,
                 "ground truths, JSON lines {\"vehicles\",\"seed\",\"peaks\":[{\"x\",\"y\",\"c\"}]}; the runs use "
                 "the lines whose \"vehicles\" equals --vehicles")
      ->type_name("PATH");
  app.add_option("--generate", o.generate,
                 "instead of --truths: N seeded ground truths from the paper's rules (peaks near the map's "
                 "named inlets), seeds --seed .. --seed+N-1 (default 10)")
      ->check(CLI::Range(1, 100000))
      ->type_name("N");
  app.add_option("--seed", o.seed, "first seed for --generate (default 1000001)")->type_name("S");
  app.add_option("--vehicles", o.vehicles, "fleet size (default 4)")->check(CLI::Range(1, 64))->type_name("N");
  app.add_option("--planner", planner_names,
                 "repeatable; lawnmower, classic_pso, egpso_explore, egpso_exploit, epsilon_greedy, "
                 "aquafel_federated, aquafel_centralized, or all (default all)")
      ->type_name("NAME")
      ->take_all()
      ->allow_extra_args(false)
      ->check([](const std::string& n) -> std::string {
        Planner p;
        return n == "all" || parse_planner(n, &p) ? "" : "unknown planner '" + n + "'";
      });
  app.add_option("--profile", profile,
                 "reference (authors' code), paper (paper's text) or improved (default reference); see "
                 "docs/profiles.md")
      ->check(CLI::IsMember({"reference", "paper", "improved"}))
      ->type_name("NAME");
  app.add_option("--exploration-km", o.exploration_km, "AquaFeL exploration distance (default 10)")
      ->check(CLI::Range(1e-3, 1000.0))
      ->type_name("X");
  app.add_option("--total-km", o.total_km, "distance budget per vehicle, phases included (default 20)")
      ->check(CLI::Range(1e-3, 1000.0))
      ->type_name("X");
  app.add_flag("--sweep", o.sweep,
               "run the exploration/exploitation sweep of the paper's Table d4v instead: AquaFeL (first "
               "--planner of the two AquaFeL ones, default federated) with exploration 5..30 km by 5, "
               "total 30 km, lake MSE at 5..30 km");
  std::vector<double> drift;
  app.add_option("--drift", drift,
                 "moving pollution: every truth's peaks drift at SPEED m/s towards compass HEADING degrees "
                 "(0 north, 90 east); score against the field at the mission's end")
      ->expected(2)
      ->delimiter(',')
      ->type_name("SPEED,HEADING");
  app.add_option("--boat-speed", o.boat_speed_mps, "boats' speed in m/s: the mission clock of a drifting truth (default 2)")
      ->check(CLI::Range(1e-3, 100.0))
      ->type_name("MPS");
  app.add_option("--parameters", o.parameters,
                 "water parameters per sample (default 1): parameter 0's truth is the run's, parameter k's the "
                 "truth k records after it (cyclic); every learner keeps one model per parameter and the swarm "
                 "steers by their contamination index; summary.json has per_parameter")
      ->check(CLI::Range(1, 8))
      ->type_name("K");
  app.add_option("--single-parameter", o.single_parameter,
                 "with --parameters K: one-parameter missions on parameter k's truth instead (the K single "
                 "missions a K-parameter mission replaces)")
      ->check(CLI::Range(0, 7))
      ->type_name("k");
  app.add_option("--set", sets, set_option_help())
      ->type_name("KEY=VALUE")
      ->take_all()
      ->allow_extra_args(false)
      ->check([](const std::string& kv) -> std::string {
        const auto eq = kv.find('=');
        if (eq == std::string::npos) return "needs KEY=VALUE, got '" + kv + "'";
        return check_override(kv.substr(0, eq), kv.substr(eq + 1));
      });
  app.add_option("--threads", o.threads, "worker threads (default 2)")->check(CLI::Range(1, 256))->type_name("N");
  app.add_option("--repeats", o.repeats,
                 "runs per ground truth with different vehicle random streams (default 1; run k uses mission "
                 "seed = truth seed + 1000003 k)")
      ->check(CLI::Range(1, 100000))
      ->type_name("K");
  CLI::Option* out_option = app.add_option("--out", o.out, "results folder (created)")->type_name("DIR");
  app.add_flag("--figures", o.figures, "write the figures");
  app.add_flag("--list-params", o.list_params,
               "print the mission parameter table (Markdown, as in docs/profiles.md) and exit");
  app.add_flag("--quiet", o.quiet,
               "no progress line (runs done, elapsed time, ETA: drawn on stderr only when it is a terminal, "
               "so CI logs stay clean without it)");
  const cli::Outcome parsed = cli::parse(app, argc, argv, out_stream, err_stream);
  if (!parsed.proceed) return parsed;
  if (o.list_params) {
    out_stream << io::mission_params_markdown();
    return cli::Outcome::exit(0);
  }
  if (!*out_option) return cli::usage_error(err_stream, "aquafel-experiment", "--out is required");
  parse_profile(profile, &o.profile);
  if (o.single_parameter >= o.parameters)
    return cli::usage_error(err_stream, "aquafel-experiment",
                            "--single-parameter " + std::to_string(o.single_parameter) + " needs --parameters > " +
                                std::to_string(o.single_parameter));
  if (!drift.empty()) {
    if (!(drift[0] >= 0) || !std::isfinite(drift[0]) || !std::isfinite(drift[1]))
      return cli::usage_error(err_stream, "aquafel-experiment", "--drift: SPEED must be a number >= 0 and HEADING a number");
    o.drift_speed_mps = drift[0];
    o.drift_heading_deg = drift[1];
  }
  if (planner_names.empty()) planner_names.push_back("all");
  for (const auto& n : planner_names) {
    if (n == "all") {
      for (Planner p : all_planners()) o.planners.push_back(p);
      continue;
    }
    Planner p;
    parse_planner(n, &p);
    o.planners.push_back(p);
  }
  for (const auto& kv : sets) {
    const auto eq = kv.find('=');
    o.overrides.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    std::string warning;
    check_override(o.overrides.back().first, o.overrides.back().second, &warning);
    if (!warning.empty()) err_stream << "aquafel-experiment: warning: --set " << warning << "\n";
  }
  *out = std::move(o);
  return parsed;
}

}  // namespace aquafel::tools
