#pragma once
/// Gaussian Markov random field on the water cells: the SPDE/Matérn model of Lindgren, Rue &
/// Lindström (2011) in 2-D, alpha = 2 to 6 (nu = alpha - 1), discretised on a lattice:
///
///   Q = tau (kappa^2 I + L)^alpha,   kappa = sqrt(8 nu) / range,               (LRL11 Eq. 10)
///
/// with L the graph Laplacian of the 4-neighbour lattice (the water cells, or the mesh below;
/// kappa and range in lattice units). The lattice's edge (the shore, or the extension's edge
/// below) is one of two kinds (`edge`):
/// - Neumann (zero flux): missing neighbours are simply absent (degree = number of present
///   neighbours). It inflates the marginal variance near the edge: about 2x on a straight edge,
///   about 4x in a convex corner, more at the tip of a one-cell inlet (test
///   `ShoreVarianceIsInflatedByTheNeumannBoundary`), and it holds the posterior mean up toward the
///   edge: at the paper's peaks, which sit on the shore (at the inlets), it overestimates them.
/// - Absorbing (Robin): L + c M, M the diagonal of missing neighbours, c = 1 - exp(-kappa): a
///   missing neighbour is a ghost node that continues the decay exp(-kappa d) of the field's
///   Green's function beyond the edge. Edge variance 0.87x, corner 0.84x the interior's at
///   alpha = 2 (`AnAbsorbingEdgeRemovesMostOfTheInflation`). The precision is then
///   (kappa^2 I + L + c M)^alpha, expanded in words of L and M (`AbsorbingPrecisionIsThePowerOfItsBase`).
/// `extension` extends the lattice beyond the
/// shore by that many cells, land included, with no data there (the domain extension LRL11
/// recommend): the boundary moves out of the lake and the shore cells become interior nodes
/// (`ALatticeBeyondTheShoreRemovesTheInflation`); land narrower than twice the extension then no
/// longer separates the water on its sides, as for the dense GP. tau is set so that the marginal variance of the
/// infinite lattice equals `variance` (exact lattice integral, tends to 1/(4 pi kappa^2 tau) for
/// long ranges), so `variance` is the interior marginal variance.
///
/// Observations land on cells: y = A x + e, e ~ N(0, variance * r I) with r = noise / variance
/// fixed at the configured ratio, so the posterior precision (1/variance)(Q1 + A^T A / r), Q1 the
/// unit-variance precision, differs from the prior only on the diagonal (h = 1) or within the
/// sampled cells' elements (h > 1), always inside Q's pattern. CHOLMOD keeps one
/// symbolic analysis (the pattern never changes); each evaluation is a numeric refactorisation.
/// Marginal std: Takahashi selected inversion on the factor's pattern (Takahashi, Fagan & Chen
/// 1973; Rue & Martino 2007 Eq. 2.4).
///
/// Mesh. The field lives on the nodes of a square lattice of spacing h cells (nodes at cells
/// (h i, h j)); a cell's value is the bilinear interpolation of its element's four corner nodes
/// (the piecewise-linear basis of LRL11 on a regular mesh), so y = A x + e with up to four
/// weights per row of A. h = 1 is the cell lattice itself (A = I on the covered cells). The
/// nodes are those that some covered water cell weights, linked to their 4 lattice neighbours
/// among them (Neumann shore on the mesh); kappa and tau are taken in node units (range / h).
/// A^T A couples only nodes of one element, all on Q's 13-point pattern. Marginal std of a cell:
/// a^T Sigma a from the Takahashi entries of its element's node pairs (on the factor's pattern).
/// With h > 1 a land strip narrower than h no longer separates water on its two sides, and
/// details finer than h are smoothed; h is `mesh_spacing`, or the smallest spacing with at most
/// `max_nodes` nodes. A Gmrf may cover only some water cells (a zone): elsewhere it reports the
/// prior (mean 0, std sqrt(variance)) and ignores samples.
///
/// Hyper-parameters: ML-II on log(range) (coarse log grid,
/// then golden section; later fits start near the last range), the variance profiled out in
/// closed form (sigma^2 = q / n, q = y^T (C_A + r I)^-1 y with C_A the prior correlation of the
/// sampled cells).
#include <Eigen/SparseCore>
#include <memory>
#include <string>
#include <vector>

#include "aquafel/core/gp.hpp"
#include "aquafel/core/map.hpp"

namespace aquafel {

/// How a new sample at unchanged hyper-parameters reaches the factor.
enum class GmrfUpdate {
  kRefactor,  ///< supernodal numeric refactorisation with the stored symbolic analysis
  kUpdown,    ///< rank-one update (cholmod_updown) of a simplicial LDL^T factor
};

struct GmrfConfig {
  double range = 20.0;         ///< initial practical range sqrt(8 nu) / kappa, cells
  double range_min = 0.2;      ///< ML-II lower bound, cells
  double range_max = 20.0;     ///< ML-II upper bound, cells
  double variance = 1.0;       ///< marginal variance sigma^2 (interior cells), initial or fixed
  double variance_min = 1e-2;  ///< bounds of the profiled variance
  double variance_max = 1e2;
  double noise = 1e-6;       ///< observation noise variance at `variance` (the ratio r is kept)
  bool optimise = true;      ///< ML-II on log(range); false: keep `range`
  bool fit_variance = true;  ///< profile sigma^2 = q / n (clamped to the bounds); false: keep it
  int grid_points = 5;       ///< coarse log-spaced grid over [range_min, range_max]
  double log_range_tolerance = 0.05;  ///< golden section stops at this width of log(range)
  int max_evaluations = 20;           ///< likelihood evaluations (numeric factorisations) per fit
  /// After the first fit, search within a factor 2 of the last range first (fewer evaluations);
  /// the full grid search when the optimum is at that bracket's edge.
  bool warm_start = true;
  GmrfUpdate update = GmrfUpdate::kRefactor;
  /// SPDE exponent: Q = tau (kappa^2 I + L)^alpha, Matern smoothness nu = alpha - 1 (2 to 6).
  int alpha = 2;
  int mesh_spacing = 0;     ///< lattice spacing h in cells; 0 = the smallest h with <= max_nodes
  int max_nodes = 1 << 30;  ///< node budget of the automatic spacing (default: h = 1)
  /// Domain extension, cells: the lattice also has every node within this distance (Chebyshev,
  /// rounded up to whole nodes) of the covered water's nodes, land included, with no
  /// observations; the lattice's edge (`edge`) moves out to its edge. 0: the shore is the edge.
  int extension = 0;
  /// Edge of the lattice: kAbsorbing adds (1 - exp(-kappa)) per missing 4-neighbour to the
  /// diagonal of kappa^2 I + L (kappa in node units), the ghost node beyond the edge continuing
  /// the decay exp(-kappa d) of the Matern field's Green's function.
  GmrfEdge edge = GmrfEdge::kNeumann;
  /// Every problem at once; empty when valid.
  std::vector<std::string> validate() const;
};

struct GmrfFit {
  FitStatus status = FitStatus::kNoData;
  double range = 0.0;     ///< cells
  double variance = 0.0;  ///< profiled or fixed sigma^2
  double log_marginal_likelihood = 0.0;
  int evaluations = 0;  ///< numeric factorisations of the posterior precision
};

class Gmrf {
 public:
  /// The field covers map.water_cells() (water index order), or only the water indices in
  /// `cells` when given; results are on every water cell. The map must outlive the Gmrf.
  /// Throws std::invalid_argument on an invalid config.
  explicit Gmrf(const LakeMap& map, GmrfConfig config = {}, const std::vector<int>& cells = {});
  ~Gmrf();
  Gmrf(Gmrf&&) noexcept;
  Gmrf& operator=(Gmrf&&) noexcept;

  const GmrfConfig& config() const { return config_; }
  int num_cells() const { return n_cells_; }
  int num_nodes() const;     ///< lattice nodes of the field
  int mesh_spacing() const;  ///< h, cells
  bool covers(int cell) const;
  int size() const { return static_cast<int>(obs_cell_.size()); }  ///< samples
  double range() const { return range_; }
  double variance() const { return variance_; }
  /// Stored entries of the current Cholesky factor (0 before the first factorisation).
  long factor_nonzeros() const;

  /// Adds a sample on water index `cell`; an already sampled cell has its value overwritten
  /// (one value per cell); a cell outside the cover is ignored. Returns true when a new cell
  /// was observed. Hyper-parameters stay.
  bool add(int cell, double value);
  void clear();

  /// ML-II of range (and the profiled variance); keeps the factor at the result.
  GmrfFit fit();
  /// Posterior mean on every water cell (sparse solves; the prior mean 0 without data).
  void mean(double* out);
  /// Posterior marginal std on every water cell (Takahashi selected inversion).
  void stddev(double* out);

  /// Profiled log marginal likelihood at `range` (fresh numeric factorisation); the variance it
  /// implies in `variance` (may be nullptr). False on a numerical failure.
  bool log_likelihood(double range, double* lml, double* variance);

  /// Q1 + A^T A / r scaled by 1/variance at the current hyper-parameters, on the nodes (full
  /// symmetric; for tests and diagnostics).
  Eigen::SparseMatrix<double> posterior_precision() const;
  /// A: water cells x nodes, the bilinear weights (rows of uncovered cells empty).
  Eigen::SparseMatrix<double> observation_matrix() const;
  /// tau of the unit-variance precision at `range` (lattice-exact, see the file comment).
  static double unit_tau(double range, int alpha = 2);

 private:
  struct Impl;
  bool factorise(double range, double* lml, double* variance);
  void precision_values(double range, double* x) const;  ///< the lower pattern's values
  bool solve_mean();
  double mean_at(int cell) const;  ///< interpolated node mean
  void ensure_current();

  GmrfConfig config_;
  const LakeMap* map_;
  int n_cells_ = 0;
  std::vector<int> obs_cell_;  ///< water index per sample
  std::vector<double> obs_value_;
  std::vector<int> obs_of_cell_;  ///< sample index per water cell (-1 = none)
  double range_ = 0.0;
  double variance_ = 0.0;
  bool fitted_ = false;  ///< a fit() with data happened since construction / clear()
  std::unique_ptr<Impl> impl_;
};

}  // namespace aquafel
