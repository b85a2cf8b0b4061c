#include "aquafel/core/gp.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

namespace aquafel {
namespace {
constexpr int kTableSize = 1024;  // |dx|, |dy| up to 1023 cells from the table, beyond by exp()
constexpr double kLog2Pi = 1.8378770664093453;

/// Factor lineages are unique across all GaussianProcess objects, so a GpQuery used with another
/// process never mistakes that process's factor for the one it cached.
std::uint64_t new_lineage() {
  static std::atomic<std::uint64_t> next{1};
  return next.fetch_add(1, std::memory_order_relaxed);
}

int grown(int needed, int capacity) {
  int c = std::max(capacity, 16);
  while (c < needed) c *= 2;
  return c;
}
}  // namespace

struct GaussianProcess::Factor {
  double ls = 0.0;
  std::vector<double> table;  ///< e[d] = exp(-d^2 / (2 ls^2))
  Eigen::MatrixXd L;          ///< capacity x capacity; lower triangle of rows/cols 0..n-1 valid
  int n = 0;
  std::uint64_t lineage = 0;
  double trace = 0.0;  ///< tr(K^-1 dK/dlog l) over rows 0..n-1 (maintained for the anchor)
};

const char* to_string(GpBackend b) { return b == GpBackend::kGmrf ? "gmrf" : "dense"; }

bool parse_gp_backend(const std::string& s, GpBackend* out) {
  if (s == "dense") *out = GpBackend::kDense;
  else if (s == "gmrf") *out = GpBackend::kGmrf;
  else return false;
  return true;
}

std::vector<std::string> GpConfig::validate() const {
  std::vector<std::string> p;
  if (!(length_scale_min > 0)) p.push_back("gp.length_scale_min must be > 0");
  if (!(length_scale_max >= length_scale_min))
    p.push_back("gp.length_scale_max must be >= gp.length_scale_min");
  if (!(length_scale >= length_scale_min && length_scale <= length_scale_max))
    p.push_back("gp.length_scale must lie within [length_scale_min, length_scale_max]");
  if (!(signal_variance > 0)) p.push_back("gp.signal_variance must be > 0");
  if (!(noise > 0)) p.push_back("gp.noise must be > 0 (it is the Cholesky jitter)");
  if (!(gradient_tolerance > 0)) p.push_back("gp.gradient_tolerance must be > 0");
  if (max_evaluations < 1) p.push_back("gp.max_evaluations must be >= 1");
  if (gmrf_alpha < 2 || gmrf_alpha > 6) p.push_back("model.alpha must be 2, 3, 4, 5 or 6");
  if (gmrf_mesh_spacing < 0) p.push_back("model.mesh_spacing must be >= 0 (0 = from max_nodes)");
  if (gmrf_max_nodes < 1) p.push_back("model.max_nodes must be >= 1");
  if (gmrf_extension < 0) p.push_back("model.extension must be >= 0");
  if (!(gmrf_range_max >= 0)) p.push_back("model.range_max must be >= 0 (0 = 4 length_scale_max)");
  if (gmrf_range_max > 0 && gmrf_range_max < 2.0 * length_scale)
    p.push_back("model.range_max must be >= 2 length_scale (the initial range)");
  if (!(gmrf_refit_growth >= 0)) p.push_back("model.refit_growth must be >= 0");
  if (drift_estimate && backend != GpBackend::kDense)
    p.push_back("model.drift: estimate needs model.backend dense (the GMRF would rebuild its lattice at every fit)");
  if (!(drift_max > 0)) p.push_back("model.drift_max must be > 0");
  if (drift_speeds < 1 || drift_headings < 1) p.push_back("model: drift_speeds and drift_headings must be >= 1");
  if (!(drift_refit_growth >= 0)) p.push_back("model: drift_refit_growth must be >= 0");
  for (const std::string& q : validate_parameters(parameters)) p.push_back(q);
  if (drift_estimate && parameters.size() > 1)
    p.push_back("model.drift: estimate takes one water parameter (the mission lists " +
                std::to_string(parameters.size()) + ")");
  return p;
}

GaussianProcess::GaussianProcess(GpConfig config)
    : config_(config),
      ls_(config.length_scale),
      anchor_(std::make_unique<Factor>()),
      current_(std::make_unique<Factor>()) {
  auto problems = config_.validate();
  if (!problems.empty()) throw std::invalid_argument("GpConfig: " + join_problems(problems));
  anchor_->ls = config_.length_scale;
  ensure_table(anchor_->ls, anchor_->table);
  anchor_->lineage = new_lineage();
}

GaussianProcess::~GaussianProcess() = default;
GaussianProcess::GaussianProcess(GaussianProcess&&) noexcept = default;
GaussianProcess& GaussianProcess::operator=(GaussianProcess&&) noexcept = default;

void GaussianProcess::ensure_table(double ls, std::vector<double>& table) const {
  table.resize(kTableSize);
  const double inv = 1.0 / (2.0 * ls * ls);
  for (int d = 0; d < kTableSize; ++d) table[d] = std::exp(-double(d) * d * inv);
}

double GaussianProcess::kernel(const Factor& f, Cell a, Cell b) const {
  const int dx = std::abs(a.x - b.x), dy = std::abs(a.y - b.y);
  if (dx < kTableSize && dy < kTableSize) return config_.signal_variance * f.table[dx] * f.table[dy];
  const double d2 = double(dx) * dx + double(dy) * dy;  // maps wider than the table
  return config_.signal_variance * std::exp(-d2 / (2.0 * f.ls * f.ls));
}

void GaussianProcess::clear() {
  x_.clear();
  y_.clear();
  ls_ = config_.length_scale;
  anchor_ = std::make_unique<Factor>();
  anchor_->ls = config_.length_scale;
  ensure_table(anchor_->ls, anchor_->table);
  anchor_->lineage = new_lineage();
  current_ = std::make_unique<Factor>();
  use_anchor_ = true;
  stale_ = false;
}

bool GaussianProcess::add(Cell cell, double value) {
  for (std::size_t i = 0; i < x_.size(); ++i)
    if (x_[i] == cell) {
      y_[i] = value;
      return false;
    }
  x_.push_back(cell);
  y_.push_back(value);
  extend_anchor();
  stale_ = !use_anchor_;  // the fitted factor is refactorised lazily if used before a fit()
  return true;
}

// Border update of the anchor Cholesky factor: K' = [K k; k^T kappa] -> L' = [L 0; l^T d] with
// L l = k, d = sqrt(kappa - l^T l). The gradient's trace term gains w^T dK' w where w is the new
// (last) row of L'^-1 = [-(L^-T l)/d, 1/d]; the earlier rows of L'^-1 are unchanged.
void GaussianProcess::extend_anchor() {
  Factor& f = *anchor_;
  const int n = f.n;
  if (n + 1 > f.L.rows()) {
    const int cap = grown(n + 1, static_cast<int>(f.L.rows()));
    f.L.conservativeResize(cap, cap);
  }
  const Cell c = x_[n];
  Eigen::VectorXd k(n);
  for (int i = 0; i < n; ++i) k[i] = kernel(f, x_[i], c);
  Eigen::VectorXd l = k;
  if (n > 0) f.L.topLeftCorner(n, n).triangularView<Eigen::Lower>().solveInPlace(l);
  const double kappa = config_.signal_variance + config_.noise;
  double d2 = kappa - l.squaredNorm();
  if (!(d2 > 0)) d2 = config_.noise;  // numerically singular border: keep the jitter only
  const double d = std::sqrt(d2);
  f.L.row(n).head(n) = l.transpose();
  f.L(n, n) = d;
  // Trace increment.
  Eigen::VectorXd w(n + 1);
  if (n > 0) {
    Eigen::VectorXd u = l;
    f.L.topLeftCorner(n, n).transpose().triangularView<Eigen::Upper>().solveInPlace(u);
    w.head(n) = -u / d;
  }
  w[n] = 1.0 / d;
  const double inv_l2 = 1.0 / (f.ls * f.ls);
  double t = 0.0;
  for (int i = 0; i <= n; ++i) {
    double row = 0.0;
    for (int j = 0; j <= n; ++j) {
      if (i == j) continue;
      const double dx = x_[i].x - x_[j].x, dy = x_[i].y - x_[j].y;
      row += kernel(f, x_[i], x_[j]) * (dx * dx + dy * dy) * inv_l2 * w[j];
    }
    t += w[i] * row;
  }
  f.trace += t;
  f.n = n + 1;
}

void GaussianProcess::solve_alpha(const Factor& f, Eigen::VectorXd& z, Eigen::VectorXd* alpha) const {
  const int n = f.n;
  z = Eigen::Map<const Eigen::VectorXd>(y_.data(), n);
  f.L.topLeftCorner(n, n).triangularView<Eigen::Lower>().solveInPlace(z);
  if (alpha) {
    *alpha = z;
    f.L.topLeftCorner(n, n).transpose().triangularView<Eigen::Upper>().solveInPlace(*alpha);
  }
}

bool GaussianProcess::factorise(double ls, Factor& f, double* lml, double* grad) const {
  const int n = size();
  f.ls = ls;
  ensure_table(ls, f.table);
  f.L.resize(grown(n, 0), grown(n, 0));
  auto K = f.L.topLeftCorner(n, n);
  for (int j = 0; j < n; ++j) {
    for (int i = j; i < n; ++i) K(i, j) = kernel(f, x_[i], x_[j]);
    K(j, j) += config_.noise;
  }
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>, Eigen::Lower> llt(K);
  if (llt.info() != Eigen::Success) return false;
  f.n = n;
  f.lineage = new_lineage();
  Eigen::VectorXd z, alpha;
  solve_alpha(f, z, &alpha);
  double logdet = 0.0;
  for (int i = 0; i < n; ++i) logdet += std::log(f.L(i, i));
  if (lml) *lml = -0.5 * z.squaredNorm() - logdet - 0.5 * n * kLog2Pi;
  if (grad) {
    // dK/dlog l = K_rbf o D / l^2;  dLML = 0.5 a^T dK a - 0.5 tr(K^-1 dK), with K^-1 = W^T W,
    // W = L^-1 from a triangular solve (no matrix inverse of K is formed).
    Eigen::MatrixXd W = Eigen::MatrixXd::Identity(n, n);
    f.L.topLeftCorner(n, n).triangularView<Eigen::Lower>().solveInPlace(W);
    Eigen::MatrixXd kinv(n, n);
    kinv.setZero();
    kinv.selfadjointView<Eigen::Lower>().rankUpdate(W.transpose());
    const double inv_l2 = 1.0 / (ls * ls);
    double quad = 0.0, tr = 0.0;
    for (int j = 0; j < n; ++j)
      for (int i = j + 1; i < n; ++i) {
        const double dx = x_[i].x - x_[j].x, dy = x_[i].y - x_[j].y;
        const double dk = kernel(f, x_[i], x_[j]) * (dx * dx + dy * dy) * inv_l2;
        quad += 2.0 * alpha[i] * alpha[j] * dk;
        tr += 2.0 * kinv(i, j) * dk;
      }
    *grad = 0.5 * quad - 0.5 * tr;
  }
  return true;
}

bool GaussianProcess::log_likelihood(double ls, double* lml, double* dlml_dlogl) const {
  if (x_.empty()) return false;
  Factor f;
  return factorise(ls, f, lml, dlml_dlogl);
}

const GaussianProcess::Factor& GaussianProcess::active() const {
  if (use_anchor_) return *anchor_;
  if (stale_) {
    if (!factorise(ls_, *current_, nullptr, nullptr)) {  // cannot happen with noise > 0 in practice
      use_anchor_ = true;
      ls_ = anchor_->ls;
      return *anchor_;
    }
    stale_ = false;
  }
  return *current_;
}

FitSummary GaussianProcess::fit() {
  FitSummary s;
  const int n = size();
  if (n == 0) {
    s.status = FitStatus::kNoData;
    s.length_scale = ls_ = config_.length_scale;
    use_anchor_ = true;
    return s;
  }
  // Likelihood and gradient at the start point from the incrementally maintained anchor factor.
  const Factor& a = *anchor_;
  Eigen::VectorXd z, alpha;
  solve_alpha(a, z, &alpha);
  double logdet = 0.0;
  for (int i = 0; i < n; ++i) logdet += std::log(a.L(i, i));
  const double lml0 = -0.5 * z.squaredNorm() - logdet - 0.5 * n * kLog2Pi;
  double quad = 0.0;
  const double inv_l2 = 1.0 / (a.ls * a.ls);
  for (int j = 0; j < n; ++j)
    for (int i = j + 1; i < n; ++i) {
      const double dx = x_[i].x - x_[j].x, dy = x_[i].y - x_[j].y;
      quad += 2.0 * alpha[i] * alpha[j] * kernel(a, x_[i], x_[j]) * (dx * dx + dy * dy) * inv_l2;
    }
  const double g0 = 0.5 * quad - 0.5 * a.trace;
  const double t0 = std::log(a.ls);
  const double tlo = std::log(config_.length_scale_min), thi = std::log(config_.length_scale_max);
  const double tol = config_.gradient_tolerance;

  auto accept_anchor = [&](FitStatus st) {
    s.status = st;
    s.length_scale = ls_ = a.ls;
    s.log_marginal_likelihood = lml0;
    use_anchor_ = true;
    stale_ = false;
    return s;
  };
  if (!config_.optimise) return accept_anchor(FitStatus::kFixed);
  if (std::abs(g0) <= tol) return accept_anchor(FitStatus::kConverged);
  if (g0 > 0 && t0 >= thi) return accept_anchor(FitStatus::kAtUpperBound);
  if (g0 < 0 && t0 <= tlo) return accept_anchor(FitStatus::kAtLowerBound);

  // 1-D maximisation in theta = log l: walk uphill with doubling steps until the gradient changes
  // sign (or a bound is hit), then Illinois regula falsi on the gradient inside the bracket.
  auto f = std::move(current_);
  current_ = std::make_unique<Factor>();
  double lml = 0.0, g = 0.0;
  auto eval = [&](double t) {
    ++s.evaluations;
    return factorise(std::exp(t), *f, &lml, &g);
  };
  const double dir = g0 > 0 ? 1.0 : -1.0;
  double ta = t0, ga = g0, tb = t0, gb = g0;
  double step = 0.25;
  bool bracketed = false;
  while (s.evaluations < config_.max_evaluations) {
    tb = std::clamp(ta + dir * step, tlo, thi);
    if (!eval(tb)) {
      s.status = FitStatus::kNumericalFailure;
      return s;
    }
    gb = g;
    if (std::abs(gb) <= tol) break;
    if ((gb > 0) != (ga > 0)) {
      bracketed = true;
      break;
    }
    if (tb == tlo || tb == thi) break;  // still uphill at the bound
    ta = tb;
    ga = gb;
    step *= 2.0;
  }
  if (bracketed) {
    int side = 0;
    double fa = ga, fb = gb;
    while (s.evaluations < config_.max_evaluations && std::abs(tb - ta) > 1e-7) {
      const double tc = (ta * fb - tb * fa) / (fb - fa);
      if (!eval(tc)) {
        s.status = FitStatus::kNumericalFailure;
        return s;
      }
      if (std::abs(g) <= tol) {
        tb = tc;
        break;
      }
      if ((g > 0) == (fb > 0)) {
        tb = tc, fb = g;
        if (side == -1) fa *= 0.5;
        side = -1;
      } else {
        ta = tc, fa = g;
        if (side == 1) fb *= 0.5;
        side = 1;
      }
    }
    if (f->ls != std::exp(tb)) eval(tb);
  }
  const double t_end = std::log(f->ls);
  s.status = t_end >= thi ? FitStatus::kAtUpperBound
             : t_end <= tlo ? FitStatus::kAtLowerBound
                            : FitStatus::kConverged;
  s.length_scale = ls_ = f->ls;
  s.log_marginal_likelihood = lml;
  current_ = std::move(f);
  use_anchor_ = false;
  stale_ = false;
  return s;
}

void GaussianProcess::predict_mean(const std::vector<Cell>& cells, double* mean) const {
  const int n = size();
  const int m = static_cast<int>(cells.size());
  if (n == 0) {
    std::fill(mean, mean + m, 0.0);
    return;
  }
  const Factor& f = active();
  Eigen::VectorXd z, alpha;
  solve_alpha(f, z, &alpha);
  for (int c = 0; c < m; ++c) {
    double s = 0.0;
    for (int i = 0; i < n; ++i) s += kernel(f, x_[i], cells[c]) * alpha[i];
    mean[c] = s;
  }
}

void GaussianProcess::predict(GpQuery& q, double* mean, double* stddev) const {
  const int n = size();
  const int m = q.size();
  if (n == 0) {
    std::fill(mean, mean + m, 0.0);
    if (stddev) std::fill(stddev, stddev + m, std::sqrt(config_.signal_variance));
    return;
  }
  const Factor& f = active();
  if (q.lineage_ != f.lineage || q.rows_ > n || f.n != n) {
    q.lineage_ = f.lineage;
    q.rows_ = 0;
    q.sqnorm_ = Eigen::VectorXd::Zero(m);
  }
  if (q.v_.rows() < n || q.v_.cols() != m) q.v_.conservativeResize(grown(n, int(q.v_.rows())), m);
  const int r0 = q.rows_;
  if (r0 < n) {
    const int k = n - r0;
    Eigen::MatrixXd b(k, m);
    for (int c = 0; c < m; ++c)
      for (int i = 0; i < k; ++i) b(i, c) = kernel(f, x_[r0 + i], q.cells_[c]);
    if (r0 > 0) b.noalias() -= f.L.block(r0, 0, k, r0) * q.v_.topRows(r0);
    f.L.block(r0, r0, k, k).triangularView<Eigen::Lower>().solveInPlace(b);
    q.v_.middleRows(r0, k) = b;
    q.sqnorm_ += b.colwise().squaredNorm().transpose();
    q.rows_ = n;
  }
  Eigen::VectorXd z;
  solve_alpha(f, z, nullptr);
  Eigen::Map<Eigen::VectorXd>(mean, m).noalias() = q.v_.topRows(n).transpose() * z;
  if (stddev)
    for (int c = 0; c < m; ++c)
      stddev[c] = std::sqrt(std::max(0.0, config_.signal_variance - q.sqnorm_[c]));
}

}  // namespace aquafel
