#pragma once
/// Several water-quality parameters per sample (pH, turbidity, conductivity, ...), and the one
/// objective the planner steers by.
///
/// A mission measures K >= 1 parameters; every sample carries one value per parameter. Each
/// learner (the server's, each zone node's) keeps one GP per parameter, fitted on its own
/// (ML-II per parameter), and the zone models carry one grid per parameter. The swarm is steered
/// by a weighted-sum scalarisation, the contamination index
///
///   I(x) = sum_k w_k u_k(x) / sum_k w_k,   u_k = (v_k - lo_k) / (hi_k - lo_k)   (worse: high)
///                                          u_k = (hi_k - v_k) / (hi_k - lo_k)   (worse: low)
///
/// which maps each parameter's declared range [lo, hi] onto [0, 1] with 1 the worse end. The
/// vehicles' readings (the PSO fitness), the swarm's max-mean target and the action zones use the
/// index of the learners' means; the max-uncertainty target uses the index's std under
/// independent GPs, sqrt(sum_k (w_k s_k / (hi_k - lo_k))^2) / sum_k w_k. With one parameter of
/// range [0, 1] (the paper's normalised fields) the index is the value itself, bit for bit.
#include <string>
#include <vector>

namespace aquafel {

struct WaterParameter {
  std::string name;
  double weight = 1.0;          ///< its share of the contamination index (> 0)
  double lo = 0.0, hi = 1.0;    ///< the range that maps onto [0, 1]
  bool low_is_worse = false;    ///< e.g. dissolved oxygen: low values are the contamination
};

/// How the normalised parameters combine into the index: their weighted mean (above), or the
/// worst of them, max_k w_k u_k (a weighted Tchebycheff scalarisation: a peak of any one parameter
/// keeps its full height in the index; its std is then max_k w_k s_k / (hi_k - lo_k)).
enum class IndexRule { kWeightedMean, kWorst };
const char* to_string(IndexRule r);

/// K of a parameter list (empty = one unnamed parameter, the paper's mission).
inline int parameter_count(const std::vector<WaterParameter>& p) {
  return p.empty() ? 1 : static_cast<int>(p.size());
}

/// The contamination index of K values (values[k] of parameter k).
double contamination_index(const std::vector<WaterParameter>& p, const double* values,
                           IndexRule rule = IndexRule::kWeightedMean);
/// The index's std from the K parameters' stds (independent models).
double index_stddev(const std::vector<WaterParameter>& p, const double* stddevs,
                    IndexRule rule = IndexRule::kWeightedMean);
/// Per cell: index of K maps (maps[k][i] of parameter k at cell i) into `out`.
void index_maps(const std::vector<WaterParameter>& p, const std::vector<std::vector<double>>& means,
                const std::vector<std::vector<double>>& stddevs, std::vector<double>& mean,
                std::vector<double>& stddev, IndexRule rule = IndexRule::kWeightedMean);

/// Every problem at once (names unique and non-empty, weights > 0, hi > lo); empty when valid.
std::vector<std::string> validate_parameters(const std::vector<WaterParameter>& p);

}  // namespace aquafel
