#include "aquafel/core/parameters.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace aquafel {

const char* to_string(IndexRule r) { return r == IndexRule::kWorst ? "worst" : "mean"; }

double contamination_index(const std::vector<WaterParameter>& p, const double* v, IndexRule rule) {
  if (p.empty()) return v[0];
  double sum = 0.0, w = 0.0, worst = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double u = p[k].low_is_worse ? (p[k].hi - v[k]) / (p[k].hi - p[k].lo) : (v[k] - p[k].lo) / (p[k].hi - p[k].lo);
    sum += p[k].weight * u;
    w += p[k].weight;
    worst = std::max(worst, p[k].weight * u);
  }
  return rule == IndexRule::kWorst ? worst : sum / w;
}

double index_stddev(const std::vector<WaterParameter>& p, const double* s, IndexRule rule) {
  if (p.empty()) return s[0];
  if (p.size() == 1) return rule == IndexRule::kWorst ? p[0].weight * s[0] / (p[0].hi - p[0].lo) : s[0] / (p[0].hi - p[0].lo);
  double sum = 0.0, w = 0.0, worst = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double t = p[k].weight * s[k] / (p[k].hi - p[k].lo);
    sum += t * t;
    w += p[k].weight;
    worst = std::max(worst, t);
  }
  return rule == IndexRule::kWorst ? worst : std::sqrt(sum) / w;
}

void index_maps(const std::vector<WaterParameter>& p, const std::vector<std::vector<double>>& means,
                const std::vector<std::vector<double>>& stddevs, std::vector<double>& mean,
                std::vector<double>& stddev, IndexRule rule) {
  const std::size_t K = means.size(), n = K ? means[0].size() : 0;
  mean.resize(n);
  stddev.resize(n);
  std::vector<double> m(K), s(K);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < K; ++k) m[k] = means[k][i], s[k] = stddevs[k][i];
    mean[i] = contamination_index(p, m.data(), rule);
    stddev[i] = index_stddev(p, s.data(), rule);
  }
}

std::vector<std::string> validate_parameters(const std::vector<WaterParameter>& p) {
  std::vector<std::string> out;
  std::set<std::string> names;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const std::string at = "parameters[" + std::to_string(k) + "]";
    if (p[k].name.empty()) out.push_back(at + ": a name is required");
    else if (!names.insert(p[k].name).second) out.push_back(at + ": name '" + p[k].name + "' is used twice");
    if (!(p[k].weight > 0) || !std::isfinite(p[k].weight)) out.push_back(at + ": weight must be > 0");
    if (!(p[k].hi > p[k].lo) || !std::isfinite(p[k].lo) || !std::isfinite(p[k].hi))
      out.push_back(at + ": range [lo, hi] needs finite lo < hi");
  }
  return out;
}

}  // namespace aquafel
