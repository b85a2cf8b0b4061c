#pragma once
/// Metrics of the paper (Eqs. msecon, error, mse) on an estimate of the field. (The tables'
/// statistics are aquafel::eval's, aquafel/eval/statistics.hpp.)
#include <vector>

#include "aquafel/core/zones.hpp"

namespace aquafel {

struct RunMetrics {
  double mse_lake = 0.0;                ///< Eq. mse over all water cells
  std::vector<double> peak_error;       ///< Eq. error at each ground-truth zone's peak cell
  std::vector<double> mse_zones;        ///< Eq. msecon over each ground-truth zone, aligned
  /// The authors' code's zone MSE with its index shift (REFERENCE §8), for comparison with the
  /// paper's printed column only; not used by any decision.
  std::vector<double> mse_zones_paper_index;
  /// Moving pollution: |estimated - true drift| of each zone of the run's plan, in cells per
  /// unit of mission clock (x the boats' speed: m/s); empty unless the learners estimated it.
  std::vector<double> drift_error;
  double drift_error_lake = -1.0;  ///< the central learner's |estimated - true drift| (-1: not estimated)
};

/// `truth` and `estimate` on the water cells (water-index order); `gt_zones` computed on truth.
RunMetrics evaluate_run(const std::vector<double>& truth, const std::vector<double>& estimate,
                        const ActionZones& gt_zones);

double mean_squared_error(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace aquafel
