#pragma once
/// Metrics of the paper (Eqs. msecon, error, mse) on an estimate of the field, and the table
/// statistics.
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
};

/// `truth` and `estimate` on the water cells (water-index order); `gt_zones` computed on truth.
RunMetrics evaluate_run(const std::vector<double>& truth, const std::vector<double>& estimate,
                        const ActionZones& gt_zones);

double mean_squared_error(const std::vector<double>& a, const std::vector<double>& b);

struct Summary {
  int n = 0;
  double mean = 0.0;
  double sd = 0.0;       ///< sample standard deviation (ddof = 1)
  double pm = 0.0;       ///< 1.96 * sd, the paper's "±" (a spread, not a CI)
  double ci_lo = 0.0;    ///< 95 % confidence interval of the mean (Student t)
  double ci_hi = 0.0;
};
Summary summarise(const std::vector<double>& values);
/// Two-sided Student-t quantile t_{p, dof} (p = 0.975 for a 95 % interval).
double student_t_quantile(double p, int dof);

}  // namespace aquafel
