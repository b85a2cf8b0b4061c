#include "aquafel/eval/statistics.hpp"

#include <boost/math/distributions/students_t.hpp>

#include <cmath>
#include <stdexcept>

namespace aquafel {

double student_t_quantile(double p, int dof) {
  if (dof < 1 || !(p > 0 && p < 1)) throw std::invalid_argument("student_t_quantile: need dof >= 1 and 0 < p < 1");
  return boost::math::quantile(boost::math::students_t_distribution<double>(dof), p);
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
