#pragma once
/// Experiment runner: planners x ground truths for one fleet size, on all cores.
#include <functional>
#include <utility>
#include <string>
#include <vector>

#include "aquafel/core/simulator.hpp"
#include "aquafel/io/formats.hpp"

namespace aquafel::tools {

struct ExperimentSpec {
  std::vector<Planner> planners;
  Profile profile = Profile::kReference;
  int vehicles = 4;
  std::vector<io::TruthRecord> truths;  ///< only those with .vehicles == vehicles are used
  double exploration_km = 10.0;
  double total_km = 20.0;
  int threads = 2;
  int repeats = 1;  ///< runs per (planner, truth), mission seeds truth seed + 1000003 * k
  std::vector<double> checkpoints_km;   ///< record lake MSE at these distances
  /// Mission parameters set after the profile (--set KEY=VALUE; io/mission_params.hpp), in order.
  std::vector<std::pair<std::string, std::string>> overrides;
  /// Moving pollution: every truth's drift, cells per unit of mission clock (drift_velocity).
  Vec2 drift;
  /// Several water parameters (--parameters, --single-parameter; ExperimentOptions).
  int parameters = 1, single_parameter = -1;
};

/// Every parameter's truth of a run, drifting by spec.drift: parameter k's is the truth k records
/// after `record` among spec.truths for the fleet (cyclic), so on the paper's set of 10 each run's
/// parameters are 10 distinct paper truths. Throws std::invalid_argument when there are fewer
/// truths than parameters.
std::vector<GroundTruth> parameter_truths(const LakeMap& map, const ExperimentSpec& spec, const io::TruthRecord& record);
/// The parameter list of --parameters K: p0 .. p{K-1}, each of range [0, 1] (empty for K = 1).
std::vector<WaterParameter> unit_parameters(int k);

struct RunRecord {
  Planner planner;
  std::uint64_t seed = 0;       ///< ground-truth seed
  std::uint64_t run_seed = 0;   ///< mission (vehicle randomness) seed
  double exploration_km = 0.0;
  RunMetrics metrics;  ///< several parameters: the first's (as per_parameter[0])
  std::vector<RunMetrics> per_parameter;  ///< --parameters K > 1 in one mission: each one's
  RunResult result;  ///< kept for figures (tracks, maps)
  double wall_s = 0.0;
};

/// The problem of `--set key=value` ("" when it is valid); a deprecated key's notice in `*warning`.
std::string check_override(const std::string& key, const std::string& value, std::string* warning = nullptr);
/// The --set text of --help: every parameter it takes (from the mission parameter table).
std::string set_option_help();

/// Mission for one planner and truth (profile defaults, distances, seed from the truth).
MissionConfig mission_for(const ExperimentSpec& spec, Planner planner, std::uint64_t seed,
                          double exploration_km, const LakeMap& map);

/// Runs every (planner, truth) pair, `threads` at a time; `progress(done, total, label)` is
/// called from worker threads under a lock.
std::vector<RunRecord> run_experiment(
    const LakeMap& map, const ExperimentSpec& spec,
    const std::function<void(int, int, const std::string&)>& progress);

/// The exploration/exploitation sweep (paper Table d4v): AquaFeL with exploration distance
/// d in `exploration_km`, total `total_km`, lake MSE at every checkpoint.
std::vector<RunRecord> run_sweep(const LakeMap& map, const ExperimentSpec& spec, Planner planner,
                                 const std::vector<double>& exploration_km,
                                 const std::function<void(int, int, const std::string&)>& progress);

}  // namespace aquafel::tools
