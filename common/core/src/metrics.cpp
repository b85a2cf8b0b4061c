#include "aquafel/core/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace aquafel {

double mean_squared_error(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size() || a.empty())
    throw std::invalid_argument("mse: sizes differ or are empty");
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return s / double(a.size());
}

RunMetrics evaluate_run(const std::vector<double>& truth, const std::vector<double>& estimate,
                        const ActionZones& z) {
  RunMetrics m;
  m.mse_lake = mean_squared_error(truth, estimate);
  std::vector<int> earlier;  // cells of zones 0..k-1, ascending
  for (int k = 0; k < z.size(); ++k) {
    m.peak_error.push_back(std::abs(truth[z.centre[k]] - estimate[z.centre[k]]));
    double s = 0.0, sp = 0.0;
    for (int i : z.cells[k]) {
      s += (truth[i] - estimate[i]) * (truth[i] - estimate[i]);
      const int shift = int(std::lower_bound(earlier.begin(), earlier.end(), i) - earlier.begin());
      sp += (truth[i - shift] - estimate[i]) * (truth[i - shift] - estimate[i]);
    }
    const double n = static_cast<double>(std::max<std::size_t>(1, z.cells[k].size()));
    m.mse_zones.push_back(s / n);
    m.mse_zones_paper_index.push_back(sp / n);
    earlier.insert(earlier.end(), z.cells[k].begin(), z.cells[k].end());
    std::sort(earlier.begin(), earlier.end());
  }
  return m;
}

}  // namespace aquafel
