#pragma once
/// Gaussian-process regression on grid cells (paper Eq. musigma): zero prior mean, isotropic RBF
/// kernel k(a,b) = s2 * exp(-|a-b|^2 / (2 l^2)) with distances in cells, plus `noise` on the
/// diagonal of the training covariance (the jitter/noise term; 1e-6 as in the authors' code).
///
/// Numerics: Cholesky factors only. The length-scale l is fitted by ML-II in log space within
/// bounds using the analytic gradient; samples appended with unchanged hyper-parameters extend
/// the factor in O(n^2) (rank-one border update). Because inputs are integer cells the kernel
/// separates, k = s2 * e[|dx|] * e[|dy|], with e a per-length-scale table: no exp() per entry.
/// Prediction with standard deviation keeps V = L^-1 K*^T per query set and appends rows when
/// the factor only grew, so predicting after each sample costs O(n m) instead of O(n^2 m).
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "aquafel/core/parameters.hpp"

#include "aquafel/core/types.hpp"

namespace aquafel {

/// Which model a Learner runs: this dense GaussianProcess, or the sparse GMRF on the water cells
/// (gmrf.hpp; CHOLMOD). GaussianProcess itself ignores the field.
enum class GpBackend { kDense, kGmrf };
const char* to_string(GpBackend b);
bool parse_gp_backend(const std::string& s, GpBackend* out);

/// The GMRF lattice's outer edge (the shore without an extension, else the extension's edge;
/// gmrf.hpp). GaussianProcess ignores it.
enum class GmrfEdge {
  kNeumann,    ///< missing neighbours are absent (zero flux): reflects the field, inflates variance
  kAbsorbing,  ///< missing neighbours continue the field's decay exp(-kappa d) (a Robin edge)
};

struct GpConfig {
  GpBackend backend = GpBackend::kDense;
  double length_scale = 10.0;      ///< initial length-scale, cells (ML-II starts here every fit)
  double length_scale_min = 0.1;   ///< ML-II lower bound, cells
  double length_scale_max = 10.0;  ///< ML-II upper bound, cells
  double signal_variance = 1.0;    ///< s2, fixed
  double noise = 1e-6;             ///< added to the training diagonal (jitter / sensor noise var)
  bool optimise = true;            ///< false: keep length_scale fixed
  double gradient_tolerance = 1e-5;  ///< |dLML/dlog l| accepted as stationary
  int max_evaluations = 40;
  // The GMRF backend's own settings (gmrf.hpp; the dense GP ignores them).
  /// SPDE exponent, Matern nu = alpha - 1. 4 with the extension and the absorbing edge below: on
  /// the paper grid, in the missions, lake MSE 0.09x the dense GP's and the peak error 4.0x
  /// (alpha 6: 0.18x and 2.3x at 2.7x the time), against 1.2x and 10x with alpha 3, no extension
  /// and a Neumann shore (docs/benchmarks.md, "the shore" and "the edge").
  int gmrf_alpha = 4;
  int gmrf_mesh_spacing = 0;     ///< lattice spacing in cells; 0 = the finest within max_nodes
  int gmrf_max_nodes = 25000;    ///< node budget of the automatic spacing
  /// Domain extension beyond the shore, cells (GmrfConfig::extension); 0 = the shore is the
  /// field's boundary.
  int gmrf_extension = 10;
  /// The lattice's edge (GmrfConfig::edge); Neumann overestimates the shore's peaks
  /// (docs/benchmarks.md, "the edge").
  GmrfEdge gmrf_edge = GmrfEdge::kAbsorbing;
  /// ML-II upper bound of the Matern range, cells; 0 = 4 length_scale_max, twice the RBF
  /// mapping range = 2 l: the rougher Matern's likelihood stays at 2 l_max (measured).
  double gmrf_range_max = 0.0;
  /// ML-II refit schedule: refit when the samples grew by this fraction since the last fit
  /// (0 = after every sample, as the dense GP); in between the range and variance stay.
  double gmrf_refit_growth = 0.0;
  /// Moving pollution (Learner, `model: {drift: estimate}`): the learner estimates the field's
  /// drift and learns each sample where the field has carried it by the newest sample's clock.
  /// Dense backend only.
  bool drift_estimate = false;
  double drift_max = 0.1;        ///< largest drift searched, cells per unit of mission clock
  int drift_speeds = 5;          ///< speeds searched in (0, drift_max], with 0
  int drift_headings = 16;       ///< headings searched per speed
  double drift_refit_growth = 0.25;  ///< re-estimate when the samples grew by this fraction
  /// The water-quality parameters each sample carries (parameters.hpp; empty = one unnamed
  /// parameter): a learner keeps one model per parameter and steers by their contamination index.
  std::vector<WaterParameter> parameters;
  int num_parameters() const { return parameter_count(parameters); }
  /// How the parameters combine (parameters.hpp). Worst: on the paper's truths (3 parameters, 4
  /// ASVs) its lake MSE was 0.50x (improved) and 0.80x (reference) the weighted mean's
  /// (docs/benchmarks.md).
  IndexRule index_rule = IndexRule::kWorst;
  /// Every problem at once; empty when valid.
  std::vector<std::string> validate() const;
};

enum class FitStatus { kConverged, kAtUpperBound, kAtLowerBound, kFixed, kNoData, kNumericalFailure };

struct FitSummary {
  FitStatus status = FitStatus::kNoData;
  double length_scale = 0.0;
  double log_marginal_likelihood = 0.0;
  int evaluations = 0;  ///< likelihood evaluations with an O(n^3) factorisation
};

/// A fixed set of query cells and the cached triangular solve for them.
class GpQuery {
 public:
  explicit GpQuery(std::vector<Cell> cells) : cells_(std::move(cells)) {}
  const std::vector<Cell>& cells() const { return cells_; }
  int size() const { return static_cast<int>(cells_.size()); }

 private:
  friend class GaussianProcess;
  std::vector<Cell> cells_;
  std::uint64_t lineage_ = 0;  ///< factor lineage the cache belongs to (0 = none)
  int rows_ = 0;               ///< rows of V computed
  Eigen::MatrixXd v_;          ///< capacity x m, rows 0..rows_-1 valid
  Eigen::VectorXd sqnorm_;     ///< column sums of V^2 over the valid rows
};

class GaussianProcess {
 public:
  explicit GaussianProcess(GpConfig config = {});
  ~GaussianProcess();
  GaussianProcess(GaussianProcess&&) noexcept;
  GaussianProcess& operator=(GaussianProcess&&) noexcept;

  const GpConfig& config() const { return config_; }
  int size() const { return static_cast<int>(x_.size()); }
  const std::vector<Cell>& inputs() const { return x_; }
  const std::vector<double>& targets() const { return y_; }
  double length_scale() const { return ls_; }

  /// Adds a sample. If the cell is already in the data set its value is overwritten (the data
  /// set keeps one value per cell). Returns true when a new row was added.
  bool add(Cell cell, double value);
  /// Removes all data (hyper-parameters return to the initial length-scale).
  void clear();

  /// ML-II fit of the length-scale, starting from config().length_scale.
  FitSummary fit();

  /// Posterior mean (and std if `stddev` != nullptr) on the query cells. Without data it is the
  /// prior (mean 0, std sqrt(s2)). Uses and updates the query's cache.
  void predict(GpQuery& query, double* mean, double* stddev) const;
  /// Posterior mean only, O(n m), no cache.
  void predict_mean(const std::vector<Cell>& cells, double* mean) const;

  /// Log marginal likelihood and its derivative w.r.t. log(length-scale) at length-scale `ls`,
  /// from a fresh factorisation (exposed for tests and diagnostics).
  bool log_likelihood(double ls, double* lml, double* dlml_dlogl) const;

 private:
  struct Factor;
  void ensure_table(double ls, std::vector<double>& table) const;
  double kernel(const Factor& f, Cell a, Cell b) const;
  void extend_anchor();
  bool factorise(double ls, Factor& f, double* lml, double* grad) const;
  void solve_alpha(const Factor& f, Eigen::VectorXd& z, Eigen::VectorXd* alpha) const;
  const Factor& active() const;

  GpConfig config_;
  std::vector<Cell> x_;
  std::vector<double> y_;
  mutable double ls_;
  std::unique_ptr<Factor> anchor_;   ///< factor at config_.length_scale, grown incrementally
  mutable std::unique_ptr<Factor> current_;  ///< factor at the fitted length-scale if it differs
  mutable bool use_anchor_ = true;
  mutable bool stale_ = false;  ///< current_ misses appended samples
};

}  // namespace aquafel
