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

namespace {
// Regularised incomplete beta I_x(a, b) by Lentz's continued fraction.
double betacf(double a, double b, double x) {
  const double tiny = 1e-300;
  double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::abs(d) < tiny) d = tiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 300; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((a - 1.0 + m2) * (a + m2));
    d = 1.0 + aa * d;
    d = std::abs(d) < tiny ? tiny : d;
    c = 1.0 + aa / c;
    c = std::abs(c) < tiny ? tiny : c;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + 1.0 + m2));
    d = 1.0 + aa * d;
    d = std::abs(d) < tiny ? tiny : d;
    c = 1.0 + aa / c;
    c = std::abs(c) < tiny ? tiny : c;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < 1e-14) break;
  }
  return h;
}
double inc_beta(double a, double b, double x) {
  if (x <= 0) return 0.0;
  if (x >= 1) return 1.0;
  const double lbeta = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b);
  const double front = std::exp(lbeta + a * std::log(x) + b * std::log(1.0 - x));
  if (x < (a + 1.0) / (a + b + 2.0)) return front * betacf(a, b, x) / a;
  return 1.0 - front * betacf(b, a, 1.0 - x) / b;
}
double t_cdf(double t, int dof) {
  const double v = dof, x = v / (v + t * t);
  const double tail = 0.5 * inc_beta(v / 2.0, 0.5, x);
  return t >= 0 ? 1.0 - tail : tail;
}
}  // namespace

double student_t_quantile(double p, int dof) {
  if (dof < 1 || !(p > 0 && p < 1)) throw std::invalid_argument("student_t_quantile: bad input");
  double lo = -1e3, hi = 1e3;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (t_cdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Summary summarise(const std::vector<double>& v) {
  Summary s;
  s.n = static_cast<int>(v.size());
  if (s.n == 0) return s;
  for (double x : v) s.mean += x;
  s.mean /= s.n;
  if (s.n > 1) {
    double ss = 0.0;
    for (double x : v) ss += (x - s.mean) * (x - s.mean);
    s.sd = std::sqrt(ss / (s.n - 1));
    const double half = student_t_quantile(0.975, s.n - 1) * s.sd / std::sqrt(double(s.n));
    s.ci_lo = s.mean - half;
    s.ci_hi = s.mean + half;
  } else {
    s.ci_lo = s.ci_hi = s.mean;
  }
  s.pm = 1.96 * s.sd;
  return s;
}

}  // namespace aquafel
