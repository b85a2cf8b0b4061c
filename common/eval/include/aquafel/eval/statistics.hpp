#pragma once
/// Statistics of repeated runs for the experiment tables.
#include <vector>

namespace aquafel {

struct Summary {
  int n = 0;
  double mean = 0.0;
  double sd = 0.0;       ///< sample standard deviation (ddof = 1)
  double pm = 0.0;       ///< 1.96 * sd, the paper's "±" (a spread, not a CI)
  double ci_lo = 0.0;    ///< 95 % confidence interval of the mean (Student t)
  double ci_hi = 0.0;
};
Summary summarise(const std::vector<double>& values);
/// Student-t quantile t_{p, dof} (p = 0.975 for a two-sided 95 % interval), by Boost.Math.
/// Throws std::invalid_argument unless dof >= 1 and 0 < p < 1.
double student_t_quantile(double p, int dof);

}  // namespace aquafel
