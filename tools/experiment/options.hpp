#pragma once
/// The command line of aquafel-experiment (CLI11), parsed into a plain struct.
#include <cstdint>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "aquafel/cli/outcome.hpp"
#include "aquafel/core/mission.hpp"

namespace aquafel::tools {

struct ExperimentOptions {
  std::string map_path;  ///< default: the bundled outline (set by the caller before parsing)
  double cell_size_m = 100.0;
  std::string truths_path;
  int generate = 0;  ///< 0 = 10 when there is no --truths
  std::uint64_t seed = 1000001;
  int vehicles = 4;
  std::vector<Planner> planners;  ///< --planner, "all" expanded; empty = all
  Profile profile = Profile::kReference;
  double exploration_km = 10.0, total_km = 20.0;
  bool sweep = false, figures = false, quiet = false, list_params = false;
  std::vector<std::pair<std::string, std::string>> overrides;  ///< --set KEY=VALUE, in order
  int threads = 2, repeats = 1;
  std::string out;
  /// Moving pollution (--drift SPEED_MPS,HEADING_DEG): every truth's peaks drift; the boats
  /// travel at boat_speed_mps (the mission clock's speed, scenario clock.speed_mps).
  double drift_speed_mps = 0.0, drift_heading_deg = 0.0, boat_speed_mps = 2.0;
  /// Several water parameters (--parameters K): parameter 0's truth is the run's, parameter k's
  /// the truth k records after it (parameter_truths). --single-parameter k: one-parameter missions on
  /// parameter k's truth instead (-1: every parameter in one mission).
  int parameters = 1, single_parameter = -1;
};

/// Parses argv into `out` (whose map_path holds the default map). --set keys and values are
/// checked against the mission parameter table. --help prints to `out_stream` (exit 0), bad
/// usage to `err_stream` (exit 2, naming the option). Never exits the process.
cli::Outcome parse_experiment_options(int argc, const char* const* argv, ExperimentOptions* out,
                                      std::ostream& out_stream, std::ostream& err_stream);

}  // namespace aquafel::tools
