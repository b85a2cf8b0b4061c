#include "aquafel/core/gmrf.hpp"

#include <cholmod.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "selected_inverse.hpp"

namespace aquafel {
namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kLog2Pi = 1.8378770664093453;
constexpr double kInf = std::numeric_limits<double>::infinity();
const double kSqrt8 = std::sqrt(8.0);  ///< sqrt(8 nu), nu = 1

/// A lower-triangle CSC pattern (rows sorted, diagonal first) with the values of the parts
/// the precision is assembled from: Q = tau (kappa^4 I + 2 kappa^2 L + L^2), M = kappa^2 I + L.
struct Pattern {
  std::vector<int> p, i;
  std::vector<double> id, lap, lap2;
};

Pattern lattice_pattern(const LakeMap& map, bool squared) {
  const auto& cells = map.water_cells();
  const int n = map.num_water();
  std::vector<std::vector<int>> nb(n);
  for (int j = 0; j < n; ++j) {
    const Cell c = cells[j];
    for (Cell d :
         {Cell{c.x - 1, c.y}, Cell{c.x + 1, c.y}, Cell{c.x, c.y - 1}, Cell{c.x, c.y + 1}}) {
      const int k = map.water_index(d);
      if (k >= 0) nb[j].push_back(k);
    }
  }
  Pattern pt;
  pt.p.push_back(0);
  struct Entry {
    int row;
    double id, lap, lap2;
  };
  std::vector<Entry> col;
  auto at = [&](int row) -> Entry& {
    for (auto& e : col)
      if (e.row == row) return e;
    col.push_back({row, 0, 0, 0});
    return col.back();
  };
  for (int j = 0; j < n; ++j) {
    col.clear();
    const double dj = double(nb[j].size());
    Entry& dg = at(j);
    dg.id = 1.0, dg.lap = dj, dg.lap2 = dj * dj;
    for (int k : nb[j]) {
      const double dk = double(nb[k].size());
      if (k > j) {  // L = D - W, L^2 = D^2 - DW - WD + W^2
        Entry& e = at(k);
        e.lap -= 1.0;
        e.lap2 -= dj + dk;
      }
      if (!squared) continue;
      for (int i : nb[k])  // W^2: paths j -> k -> i
        if (i >= j) at(i).lap2 += 1.0;
    }
    std::sort(col.begin(), col.end(), [](const Entry& a, const Entry& b) { return a.row < b.row; });
    for (const Entry& e : col) {
      pt.i.push_back(e.row);
      pt.id.push_back(e.id);
      pt.lap.push_back(e.lap);
      pt.lap2.push_back(e.lap2);
    }
    pt.p.push_back(static_cast<int>(pt.i.size()));
  }
  return pt;
}

/// Marginal variance of the infinite-lattice field with Q = (kappa^2 I + L)^2 (tau = 1):
/// (2 pi)^-2 int int (kappa^2 + 4 sin^2(w1/2) + 4 sin^2(w2/2))^-2 dw, the inner integral in
/// closed form (int_0^pi (p - 2 cos w)^-2 dw = pi p / (p^2 - 4)^(3/2)), the outer by Simpson in
/// u with w = kappa sinh(u), which resolves the peak of width kappa at w = 0.
double lattice_variance(double kappa) {
  const double k2 = kappa * kappa;
  const double umax = std::asinh(kPi / kappa);
  const int steps = 512;  // even
  const double h = umax / steps;
  double sum = 0.0;
  for (int s = 0; s <= steps; ++s) {
    const double u = s * h, w = kappa * std::sinh(u), sn = std::sin(0.5 * w);
    const double a = k2 + 4.0 * sn * sn;
    const double g = (a + 2.0) / std::pow(a * (a + 4.0), 1.5) * kappa * std::cosh(u);
    sum += g * (s == 0 || s == steps ? 1.0 : (s % 2 ? 4.0 : 2.0));
  }
  return sum * h / 3.0 / kPi;
}

/// log det of the matrix a CHOLMOD factor factorises (LL^T or LDL^T, simplicial or supernodal).
double log_det(const cholmod_factor* f) {
  double s = 0.0;
  const double* x = static_cast<const double*>(f->x);
  if (f->is_super) {
    const int* sup = static_cast<const int*>(f->super);
    const int* pi = static_cast<const int*>(f->pi);
    const int* px = static_cast<const int*>(f->px);
    for (std::size_t k = 0; k < f->nsuper; ++k) {
      const int nscol = sup[k + 1] - sup[k], nsrow = pi[k + 1] - pi[k];
      for (int c = 0; c < nscol; ++c) s += 2.0 * std::log(x[px[k] + c * nsrow + c]);
    }
    return s;
  }
  const int* p = static_cast<const int*>(f->p);
  for (std::size_t j = 0; j < f->n; ++j) s += (f->is_ll ? 2.0 : 1.0) * std::log(x[p[j]]);
  return s;
}
}  // namespace

std::vector<std::string> GmrfConfig::validate() const {
  std::vector<std::string> p;
  if (!(range_min > 0)) p.push_back("gmrf.range_min must be > 0");
  if (!(range_max >= range_min)) p.push_back("gmrf.range_max must be >= gmrf.range_min");
  if (!(range >= range_min && range <= range_max))
    p.push_back("gmrf.range must lie within [range_min, range_max]");
  if (!(variance_min > 0)) p.push_back("gmrf.variance_min must be > 0");
  if (!(variance_max >= variance_min)) p.push_back("gmrf.variance_max must be >= variance_min");
  if (!(variance >= variance_min && variance <= variance_max))
    p.push_back("gmrf.variance must lie within [variance_min, variance_max]");
  if (!(noise > 0)) p.push_back("gmrf.noise must be > 0");
  if (grid_points < 2) p.push_back("gmrf.grid_points must be >= 2");
  if (!(log_range_tolerance > 0)) p.push_back("gmrf.log_range_tolerance must be > 0");
  if (max_evaluations < 1) p.push_back("gmrf.max_evaluations must be >= 1");
  return p;
}

struct Gmrf::Impl {
  cholmod_common c;
  Pattern q, m;                 ///< posterior precision (13-point) and kappa^2 I + L (5-point)
  cholmod_sparse* a = nullptr;  ///< posterior precision, lower, values refilled per evaluation
  cholmod_sparse* mm = nullptr;
  cholmod_factor* l = nullptr;
  cholmod_factor* lm = nullptr;
  std::vector<int> iperm;  ///< factor position of each water cell
  bool valid = false;      ///< l factorises the current data at range_
  bool mean_valid = false, sd_valid = false;
  std::vector<double> mean, var;  ///< var: diag of P^-1 (unit variance)
  std::vector<double> sigma;      ///< Takahashi workspace

  Impl(const LakeMap& map, GmrfUpdate update)
      : q(lattice_pattern(map, true)), m(lattice_pattern(map, false)) {
    cholmod_start(&c);
    c.print = 0;
    c.supernodal = update == GmrfUpdate::kUpdown ? CHOLMOD_SIMPLICIAL : CHOLMOD_SUPERNODAL;
    c.final_ll = update == GmrfUpdate::kUpdown ? 0 : 1;
    // Nested dissection suits a 2-D lattice (60k cells: 20% less fill, 30% less time than
    // AMD); CHOLMOD keeps the ordering of least fill of the two.
    c.nmethods = 2;
    c.method[0].ordering = CHOLMOD_METIS;
    c.method[1].ordering = CHOLMOD_AMD;
    a = make(q);
    mm = make(m);
    l = cholmod_analyze(a, &c);
    lm = cholmod_analyze(mm, &c);
    if (!l || !lm || c.status < 0) throw std::runtime_error("Gmrf: CHOLMOD analysis failed");
    const int* perm = static_cast<const int*>(l->Perm);
    iperm.resize(l->n);
    for (std::size_t k = 0; k < l->n; ++k) iperm[perm[k]] = static_cast<int>(k);
  }
  ~Impl() {
    cholmod_free_factor(&l, &c);
    cholmod_free_factor(&lm, &c);
    cholmod_free_sparse(&a, &c);
    cholmod_free_sparse(&mm, &c);
    cholmod_finish(&c);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  cholmod_sparse* make(const Pattern& pt) {
    const std::size_t n = pt.p.size() - 1;
    cholmod_sparse* s = cholmod_allocate_sparse(n, n, pt.i.size(), 1, 1, -1, CHOLMOD_REAL, &c);
    if (!s) throw std::runtime_error("Gmrf: CHOLMOD allocation failed");
    std::copy(pt.p.begin(), pt.p.end(), static_cast<int*>(s->p));
    std::copy(pt.i.begin(), pt.i.end(), static_cast<int*>(s->i));
    return s;
  }
};

double Gmrf::unit_tau(double range) { return lattice_variance(kSqrt8 / range); }

Gmrf::Gmrf(const LakeMap& map, GmrfConfig config)
    : config_(config), n_cells_(map.num_water()), range_(config.range), variance_(config.variance) {
  auto problems = config_.validate();
  if (!problems.empty()) throw std::invalid_argument("GmrfConfig: " + join_problems(problems));
  obs_of_cell_.assign(n_cells_, -1);
  impl_ = std::make_unique<Impl>(map, config_.update);
}

Gmrf::~Gmrf() = default;
Gmrf::Gmrf(Gmrf&&) noexcept = default;
Gmrf& Gmrf::operator=(Gmrf&&) noexcept = default;

void Gmrf::clear() {
  obs_cell_.clear();
  obs_value_.clear();
  obs_of_cell_.assign(n_cells_, -1);
  range_ = config_.range;
  variance_ = config_.variance;
  fitted_ = false;
  impl_->valid = impl_->mean_valid = impl_->sd_valid = false;
}

bool Gmrf::add(int cell, double value) {
  if (cell < 0 || cell >= n_cells_) throw std::out_of_range("Gmrf::add: not a water index");
  Impl& im = *impl_;
  im.mean_valid = false;
  if (obs_of_cell_[cell] >= 0) {
    obs_value_[obs_of_cell_[cell]] = value;
    return false;
  }
  obs_of_cell_[cell] = size();
  obs_cell_.push_back(cell);
  obs_value_.push_back(value);
  im.sd_valid = false;
  if (config_.update == GmrfUpdate::kUpdown && im.valid) {
    // P + e_c e_c^T / r in the factor's order (C must be permuted by the caller).
    cholmod_sparse* cs = cholmod_allocate_sparse(n_cells_, 1, 1, 1, 1, 0, CHOLMOD_REAL, &im.c);
    static_cast<int*>(cs->p)[0] = 0;
    static_cast<int*>(cs->p)[1] = 1;
    static_cast<int*>(cs->i)[0] = im.iperm[cell];
    static_cast<double*>(cs->x)[0] = std::sqrt(config_.variance / config_.noise);
    im.valid = cholmod_updown(1, cs, im.l, &im.c) != 0 && im.c.status == CHOLMOD_OK;
    cholmod_free_sparse(&cs, &im.c);
  } else {
    im.valid = false;
  }
  return true;
}

bool Gmrf::factorise(double range, double* lml, double* variance) {
  Impl& im = *impl_;
  const double kappa = kSqrt8 / range, k2 = kappa * kappa, tau = unit_tau(range);
  const double r = config_.noise / config_.variance;
  double* ax = static_cast<double*>(im.a->x);
  for (std::size_t e = 0; e < im.q.i.size(); ++e)
    ax[e] = tau * (k2 * k2 * im.q.id[e] + 2.0 * k2 * im.q.lap[e] + im.q.lap2[e]);
  for (int cell : obs_cell_) ax[im.q.p[cell]] += 1.0 / r;  // diagonal first in each column
  im.valid = im.mean_valid = im.sd_valid = false;
  if (!cholmod_factorize(im.a, im.l, &im.c) || im.c.status != CHOLMOD_OK) return false;
  im.valid = true;
  const int n = size();
  // Posterior mean mu = P^-1 A^T y / r.
  cholmod_dense* b = cholmod_zeros(n_cells_, 1, CHOLMOD_REAL, &im.c);
  double* bx = static_cast<double*>(b->x);
  for (int k = 0; k < n; ++k) bx[obs_cell_[k]] = obs_value_[k] / r;
  cholmod_dense* mu = cholmod_solve(CHOLMOD_A, im.l, b, &im.c);
  cholmod_free_dense(&b, &im.c);
  if (!mu) return false;
  const double* mx = static_cast<const double*>(mu->x);
  im.mean.assign(mx, mx + n_cells_);
  cholmod_free_dense(&mu, &im.c);
  im.mean_valid = true;
  if (!lml && !variance) return true;
  // q = y^T (C_A + r I)^-1 y = y^T (y - A mu) / r  (Woodbury).
  double q = 0.0;
  for (int k = 0; k < n; ++k) q += obs_value_[k] * (obs_value_[k] - im.mean[obs_cell_[k]]) / r;
  double s2 = config_.variance;
  if (config_.fit_variance && n > 0)
    s2 = std::clamp(q / n, config_.variance_min, config_.variance_max);
  if (variance) *variance = s2;
  if (lml) {
    // log|C_A + r I| = n log r + log|P| - log|Q1|, log|Q1| = N log tau + 2 log|kappa^2 I + L|.
    double* mx2 = static_cast<double*>(im.mm->x);
    for (std::size_t e = 0; e < im.m.i.size(); ++e) mx2[e] = k2 * im.m.id[e] + im.m.lap[e];
    if (!cholmod_factorize(im.mm, im.lm, &im.c) || im.c.status != CHOLMOD_OK) return false;
    const double logdet_q1 = n_cells_ * std::log(tau) + 2.0 * log_det(im.lm);
    const double logdet_c = n * std::log(r) + log_det(im.l) - logdet_q1;
    *lml = -0.5 * (n * kLog2Pi + n * std::log(s2) + logdet_c + q / s2);
  }
  return true;
}

bool Gmrf::log_likelihood(double range, double* lml, double* variance) {
  const bool ok = factorise(range, lml, variance);
  impl_->valid = false;  // the factor no longer matches range_
  impl_->mean_valid = false;
  return ok;
}

GmrfFit Gmrf::fit() {
  GmrfFit s;
  const int n = size();
  s.range = range_;
  s.variance = variance_;
  if (n == 0) {
    range_ = config_.range;
    variance_ = config_.variance;
    s.range = range_, s.variance = variance_;
    return s;
  }
  double best_t = std::log(range_), best_l = -kInf, best_v = variance_;
  double last_t = std::numeric_limits<double>::quiet_NaN();
  auto eval = [&](double t) {
    double l = 0, v = 0;
    ++s.evaluations;
    last_t = t;
    if (!factorise(std::exp(t), &l, &v)) return -kInf;
    if (l > best_l) best_l = l, best_t = t, best_v = v;
    return l;
  };
  if (!config_.optimise) {
    eval(std::log(config_.range));
    s.status = FitStatus::kFixed;
  } else {
    const double lo = std::log(config_.range_min), hi = std::log(config_.range_max);
    const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
    auto golden = [&](double a, double b) {
      double x1 = b - phi * (b - a), x2 = a + phi * (b - a);
      double f1 = eval(x1), f2 = eval(x2);
      while (b - a > config_.log_range_tolerance && s.evaluations < config_.max_evaluations) {
        if (f1 >= f2) {
          b = x2, x2 = x1, f2 = f1;
          x1 = b - phi * (b - a);
          f1 = eval(x1);
        } else {
          a = x1, x1 = x2, f1 = f2;
          x2 = a + phi * (b - a);
          f2 = eval(x2);
        }
      }
    };
    bool done = false;
    if (config_.warm_start && fitted_) {
      // Golden section within a factor 2 of the last fit; accepted unless the optimum sits at
      // the bracket's inner edge (then the full search below).
      const double a = std::max(lo, best_t - std::log(2.0)),
                   b = std::min(hi, best_t + std::log(2.0));
      golden(a, b);
      const double edge = 2.0 * config_.log_range_tolerance;
      done = (best_t - a > edge || a <= lo) && (b - best_t > edge || b >= hi);
    }
    if (!done) {
      // Coarse grid in log(range), then golden section inside the best point's neighbours.
      const int g = config_.grid_points;
      int bi = 0;
      double grid_best = -kInf;
      for (int k = 0; k < g; ++k) {
        const double l = eval(lo + (hi - lo) * k / (g - 1));
        if (l > grid_best) grid_best = l, bi = k;
      }
      golden(lo + (hi - lo) * std::max(bi - 1, 0) / (g - 1),
             lo + (hi - lo) * std::min(bi + 1, g - 1) / (g - 1));
    }
    s.status = !(best_l > -kInf)                            ? FitStatus::kNumericalFailure
               : best_t <= lo + config_.log_range_tolerance ? FitStatus::kAtLowerBound
               : best_t >= hi - config_.log_range_tolerance ? FitStatus::kAtUpperBound
                                                            : FitStatus::kConverged;
  }
  if (s.status == FitStatus::kNumericalFailure) return s;
  range_ = std::exp(best_t);
  variance_ = best_v;
  fitted_ = true;
  if (last_t != best_t) factorise(range_, nullptr, nullptr);  // leave the factor at the optimum
  s.range = range_;
  s.variance = variance_;
  s.log_marginal_likelihood = best_l;
  return s;
}

void Gmrf::ensure_current() {
  Impl& im = *impl_;
  if (!im.valid) {
    factorise(range_, nullptr, nullptr);
    return;
  }
  if (im.mean_valid) return;
  const double r = config_.noise / config_.variance;
  cholmod_dense* b = cholmod_zeros(n_cells_, 1, CHOLMOD_REAL, &im.c);
  double* bx = static_cast<double*>(b->x);
  for (int k = 0; k < size(); ++k) bx[obs_cell_[k]] = obs_value_[k] / r;
  cholmod_dense* mu = cholmod_solve(CHOLMOD_A, im.l, b, &im.c);
  cholmod_free_dense(&b, &im.c);
  if (!mu) return;  // out of memory: mean() leaves the previous values
  const double* mx = static_cast<const double*>(mu->x);
  im.mean.assign(mx, mx + n_cells_);
  cholmod_free_dense(&mu, &im.c);
  im.mean_valid = true;
}

void Gmrf::mean(double* out) {
  ensure_current();
  impl_->mean.resize(n_cells_, 0.0);
  std::copy(impl_->mean.begin(), impl_->mean.end(), out);
}

void Gmrf::stddev(double* out) {
  ensure_current();
  Impl& im = *impl_;
  if (!im.sd_valid) {
    cholmod_factor* f = im.l;
    cholmod_factor* copy = nullptr;
    if (!f->is_super) {  // simplicial LDL^T (updown path): a packed LL^T copy
      copy = cholmod_copy_factor(f, &im.c);
      cholmod_change_factor(CHOLMOD_REAL, 1, 0, 1, 1, copy, &im.c);
      f = copy;
    }
    detail::SupernodalView v;
    std::vector<int> cols;
    v.n = static_cast<int>(f->n);
    v.x = static_cast<const double*>(f->x);
    if (f->is_super) {
      v.nsuper = static_cast<int>(f->nsuper);
      v.super = static_cast<const int*>(f->super);
      v.pi = static_cast<const int*>(f->pi);
      v.px = static_cast<const int*>(f->px);
      v.rows = static_cast<const int*>(f->s);
    } else {  // one column per supernode
      cols.resize(f->n + 1);
      for (int j = 0; j <= v.n; ++j) cols[j] = j;
      v.nsuper = v.n;
      v.super = cols.data();
      v.pi = v.px = static_cast<const int*>(f->p);
      v.rows = static_cast<const int*>(f->i);
    }
    std::vector<double> d;
    detail::takahashi_diagonal(v, im.sigma, d);
    const int* perm = static_cast<const int*>(f->Perm);
    im.var.resize(n_cells_);
    for (int k = 0; k < n_cells_; ++k) im.var[perm[k]] = d[k];
    if (copy) cholmod_free_factor(&copy, &im.c);
    im.sd_valid = true;
  }
  for (int k = 0; k < n_cells_; ++k) out[k] = std::sqrt(std::max(0.0, variance_ * im.var[k]));
}

long Gmrf::factor_nonzeros() const {
  const cholmod_factor* f = impl_->l;
  if (f->xtype == CHOLMOD_PATTERN) return 0;
  if (f->is_super) return static_cast<const int*>(f->px)[f->nsuper];
  long nz = 0;
  for (std::size_t j = 0; j < f->n; ++j) nz += static_cast<const int*>(f->nz)[j];
  return nz;
}

Eigen::SparseMatrix<double> Gmrf::posterior_precision() const {
  const Impl& im = *impl_;
  const double kappa = kSqrt8 / range_, k2 = kappa * kappa, tau = unit_tau(range_);
  const double r = config_.noise / config_.variance;
  std::vector<Eigen::Triplet<double>> t;
  for (int j = 0; j < n_cells_; ++j)
    for (int e = im.q.p[j]; e < im.q.p[j + 1]; ++e) {
      double v = tau * (k2 * k2 * im.q.id[e] + 2.0 * k2 * im.q.lap[e] + im.q.lap2[e]);
      const int i = im.q.i[e];
      if (i == j && obs_of_cell_[j] >= 0) v += 1.0 / r;
      v /= variance_;
      t.emplace_back(i, j, v);
      if (i != j) t.emplace_back(j, i, v);
    }
  Eigen::SparseMatrix<double> p(n_cells_, n_cells_);
  p.setFromTriplets(t.begin(), t.end());
  return p;
}

}  // namespace aquafel
