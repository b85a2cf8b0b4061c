#include "aquafel/core/gmrf.hpp"

#include <cholmod.h>

#include <Eigen/SparseCore>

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
/// kappa at practical range `range`: sqrt(8 nu) / range, nu = alpha - 1 in 2-D.
double kappa_of(double range, int alpha) { return std::sqrt(8.0 * (alpha - 1)) / range; }

/// A lower-triangle CSC pattern (rows sorted, diagonal first) of (kappa^2 I + L + c M)^alpha,
/// with M the diagonal of each node's missing lattice neighbours (the edge's absorbing term, c = 0
/// for a Neumann edge), and the values of its parts on it: (L + c M)^k = sum_j c^j word[k][j],
/// word[k][j] the sum of the products of k factors of which j are M (j = 0 only for a Neumann
/// edge), so that (kappa^2 I + L + c M)^alpha = sum_k C(alpha, k) kappa^(2 (alpha - k)) (L + c M)^k.
/// word[k][0] = L^k is stored on every entry; the words with M only where they are not zero
/// (within alpha steps of the edge).
struct Pattern {
  struct Word {
    std::vector<int> entry;  ///< empty: every entry of the pattern
    std::vector<double> value;
  };
  std::vector<int> p, i;
  std::vector<std::vector<Word>> word;  ///< [k][j]
};

/// Values of the pattern at kappa^2 and edge coefficient c: (kappa^2 I + L + c M)^alpha, times
/// `scale`.
void pattern_values(const Pattern& pt, double k2, double c, double scale, double* x) {
  const int alpha = static_cast<int>(pt.word.size()) - 1;
  std::vector<std::vector<double>> coef(alpha + 1);
  for (int k = 0; k <= alpha; ++k) {
    double binom = 1.0;
    for (int t = 0; t < k; ++t) binom = binom * (alpha - t) / (t + 1);
    for (std::size_t j = 0; j < pt.word[k].size(); ++j)
      coef[k].push_back(scale * binom * std::pow(k2, alpha - k) * std::pow(c, double(j)));
  }
  for (std::size_t e = 0; e < pt.i.size(); ++e) {
    double v = 0.0;
    for (int k = 0; k <= alpha; ++k) v += coef[k][0] * pt.word[k][0].value[e];
    x[e] = v;
  }
  for (int k = 1; k <= alpha; ++k)
    for (std::size_t j = 1; j < coef[k].size(); ++j) {
      const auto& w = pt.word[k][j];
      for (std::size_t t = 0; t < w.entry.size(); ++t) x[w.entry[t]] += coef[k][j] * w.value[t];
    }
}

/// The lattice the field lives on: nodes at cells (h i, h j) of the map; present when some
/// covered water cell gives them a positive bilinear weight (h = 1: the covered cells).
struct NodeGrid {
  int h = 1;
  int ox = 0, oy = 0, nx = 0, ny = 0;  ///< bounding box of the node lattice indices
  std::vector<int> index;              ///< nx * ny, -1 = absent
  std::vector<Cell> nodes;             ///< lattice indices (i, j), y-major
  int at(int i, int j) const {
    i -= ox, j -= oy;
    return (i < 0 || j < 0 || i >= nx || j >= ny) ? -1 : index[std::size_t(j) * nx + i];
  }
};

/// The bilinear weights of cell c on the lattice of spacing h: f(i, j, w) for every corner of
/// its element with w > 0 (one corner with w = 1 when h = 1).
template <class F>
void corners(Cell c, int h, F&& f) {
  const int i = c.x / h, j = c.y / h;
  const double u = double(c.x - h * i) / h, v = double(c.y - h * j) / h;
  f(i, j, (1.0 - u) * (1.0 - v));
  if (u > 0) f(i + 1, j, u * (1.0 - v));
  if (v > 0) f(i, j + 1, (1.0 - u) * v);
  if (u > 0 && v > 0) f(i + 1, j + 1, u * v);
}

/// Nodes of spacing h for the covered water cells (all when `covered` is empty), and every
/// lattice node within `extension` nodes of them (Chebyshev distance): the domain extension
/// beyond the shore.
NodeGrid node_grid(const LakeMap& map, const std::vector<char>& covered, int h, int extension) {
  NodeGrid g;
  g.h = h;
  g.ox = map.min_water_x() / h - extension, g.oy = map.min_water_y() / h - extension;
  g.nx = map.max_water_x() / h + 2 + extension - g.ox, g.ny = map.max_water_y() / h + 2 + extension - g.oy;
  std::vector<char> used(std::size_t(g.nx) * g.ny, 0);
  const auto& cells = map.water_cells();
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (!covered.empty() && !covered[k]) continue;
    corners(cells[k], h, [&](int i, int j, double) {
      used[std::size_t(j - g.oy) * g.nx + (i - g.ox)] = 1;
    });
  }
  if (extension > 0) {  // dilate by a (2 extension + 1)^2 square: rows, then columns (running counts)
    auto dilate = [&](int len, int lines, std::size_t step, std::size_t line_step) {
      std::vector<char> line(len);
      for (int l = 0; l < lines; ++l) {
        for (int t = 0; t < len; ++t) line[t] = used[l * line_step + t * step];
        int count = 0;  // used entries within [t - extension, t + extension]
        for (int t = 0; t < std::min(len, extension); ++t) count += line[t];
        for (int t = 0; t < len; ++t) {
          if (t + extension < len) count += line[t + extension];
          if (t - extension - 1 >= 0) count -= line[t - extension - 1];
          used[l * line_step + t * step] = count > 0;
        }
      }
    };
    dilate(g.nx, g.ny, 1, std::size_t(g.nx));
    dilate(g.ny, g.nx, std::size_t(g.nx), 1);
  }
  g.index.assign(used.size(), -1);
  for (std::size_t f = 0; f < used.size(); ++f)
    if (used[f]) {
      g.index[f] = static_cast<int>(g.nodes.size());
      g.nodes.push_back({g.ox + int(f % g.nx), g.oy + int(f / g.nx)});
    }
  return g;
}

Pattern lattice_pattern(const NodeGrid& g, int alpha, bool absorbing) {
  using Sp = Eigen::SparseMatrix<double>;
  const int n = static_cast<int>(g.nodes.size());
  std::vector<Eigen::Triplet<double>> tl, ts;
  Eigen::VectorXd missing(n);
  for (int j = 0; j < n; ++j) {
    const Cell c = g.nodes[j];
    int deg = 0;
    for (Cell d :
         {Cell{c.x - 1, c.y}, Cell{c.x + 1, c.y}, Cell{c.x, c.y - 1}, Cell{c.x, c.y + 1}}) {
      const int k = g.at(d.x, d.y);
      if (k < 0) continue;
      ++deg;
      tl.emplace_back(k, j, -1.0);
      ts.emplace_back(k, j, 1.0);
    }
    tl.emplace_back(j, j, double(deg));
    ts.emplace_back(j, j, 1.0);
    missing[j] = 4 - deg;
  }
  Sp lap(n, n), step(n, n);
  lap.setFromTriplets(tl.begin(), tl.end());
  step.setFromTriplets(ts.begin(), ts.end());
  // The pattern: (I + W)^alpha, positive entries (no cancellation), lower triangle.
  Sp reach = step;
  for (int k = 1; k < alpha; ++k) reach = Sp(reach * step);
  Pattern pt;
  pt.p.push_back(0);
  for (int j = 0; j < n; ++j) {
    for (Sp::InnerIterator it(reach, j); it; ++it)
      if (it.row() >= j) pt.i.push_back(static_cast<int>(it.row()));
    pt.p.push_back(static_cast<int>(pt.i.size()));
  }
  // word[k][j] = word[k-1][j] L + word[k-1][j-1] M (M diagonal: a column scaling).
  std::vector<std::vector<Sp>> word(alpha + 1);
  Sp identity(n, n);
  identity.setIdentity();
  word[0].push_back(identity);
  for (int k = 1; k <= alpha; ++k) {
    const int js = absorbing ? k : 0;
    for (int j = 0; j <= js; ++j) {
      Sp w(n, n);
      if (j < k) w = word[k - 1][j] * lap;
      if (j > 0) w += Sp(word[k - 1][j - 1] * missing.asDiagonal());
      word[k].push_back(std::move(w));
    }
  }
  pt.word.resize(alpha + 1);
  for (int k = 0; k <= alpha; ++k)
    for (std::size_t m = 0; m < word[k].size(); ++m) {
      Pattern::Word out;
      if (m == 0) out.value.assign(pt.i.size(), 0.0);
      for (int j = 0; j < n; ++j) {  // merge column j of the word into the pattern's column j
        int e = pt.p[j];
        for (Sp::InnerIterator it(word[k][m], j); it; ++it) {
          if (it.row() < j) continue;
          while (pt.i[e] != it.row()) ++e;
          if (m == 0) {
            out.value[e] = it.value();
          } else if (it.value() != 0.0) {
            out.entry.push_back(e);
            out.value.push_back(it.value());
          }
        }
      }
      pt.word[k].push_back(std::move(out));
    }
  return pt;
}

/// The absorbing edge's coefficient at kappa (node units): a missing neighbour is a ghost node
/// that continues the field's decay exp(-kappa d) beyond the edge, u_ghost = exp(-kappa) u, so
/// the Laplacian's term u - u_ghost adds (1 - exp(-kappa)) u per missing neighbour.
double edge_coefficient(GmrfEdge edge, double kappa) {
  return edge == GmrfEdge::kAbsorbing ? 1.0 - std::exp(-kappa) : 0.0;
}

/// Marginal variance of the infinite-lattice field with Q = (kappa^2 I + L)^alpha (tau = 1),
/// alpha = 2 to 6: (2 pi)^-2 int int (kappa^2 + 4 sin^2(w1/2) + 4 sin^2(w2/2))^-alpha dw, the
/// inner integral in closed form (alpha = 2: int_0^pi (p - 2 cos w)^-2 dw = pi p / (p^2 - 4)^1.5),
/// the outer by Simpson in u with w = kappa sinh(u), which resolves the peak of width kappa at 0.
double lattice_variance(double kappa, int alpha) {
  const double k2 = kappa * kappa;
  const double umax = std::asinh(kPi / kappa);
  const int steps = 512;  // even
  const double h = umax / steps;
  double sum = 0.0;
  for (int s = 0; s <= steps; ++s) {
    const double u = s * h, w = kappa * std::sinh(u), sn = std::sin(0.5 * w);
    const double a = k2 + 4.0 * sn * sn;
    // int_0^pi (p - 2 cos w)^-alpha dw / pi, p = a + 2, p^2 - 4 = a (a + 4): from
    // pi (p^2 - 4)^-1/2 (alpha = 1) by I_(alpha+1) = -I_alpha' / alpha.
    const double p = a + 2.0, d = a * (a + 4.0);
    double inner;  // I_alpha(p) d^(alpha - 1/2)
    switch (alpha) {
      case 2: inner = p; break;
      case 3: inner = p * p + 2.0; break;
      case 4: inner = p * (p * p + 6.0); break;
      case 5: inner = p * p * (p * p + 12.0) + 6.0; break;
      default: inner = p * (p * p * (p * p + 20.0) + 30.0); break;  // 6
    }
    inner /= std::pow(d, alpha - 0.5);
    const double g = inner * kappa * std::cosh(u);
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
  if (mesh_spacing < 0) p.push_back("gmrf.mesh_spacing must be >= 0 (0 = from max_nodes)");
  if (max_nodes < 1) p.push_back("gmrf.max_nodes must be >= 1");
  if (alpha < 2 || alpha > 6) p.push_back("gmrf.alpha must be 2, 3, 4, 5 or 6");
  if (extension < 0) p.push_back("gmrf.extension must be >= 0");
  return p;
}


struct Gmrf::Impl {
  cholmod_common c;
  NodeGrid grid;
  std::vector<char> covered;    ///< per water index (empty: every water cell)
  Pattern q, m;  ///< posterior precision ((kappa^2 I + L + c M)^alpha) and its base (5-point)
  cholmod_sparse* a = nullptr;  ///< posterior precision, lower, values refilled per evaluation
  cholmod_sparse* mm = nullptr;
  cholmod_factor* l = nullptr;
  cholmod_factor* lm = nullptr;
  std::vector<int> iperm;  ///< factor position of each node
  bool valid = false;      ///< l factorises the current data at range_
  bool mean_valid = false, sd_valid = false;
  std::vector<double> mean;  ///< on the nodes
  std::vector<double> var;   ///< diag of A P^-1 A^T on the water cells (unit variance)
  std::vector<double> sigma;  ///< Takahashi workspace

  Impl(const LakeMap& map, const GmrfConfig& config, const std::vector<int>& cells) {
    if (!cells.empty()) {
      covered.assign(map.num_water(), 0);
      for (int w : cells) covered.at(w) = 1;
    }
    int h = config.mesh_spacing;
    const auto extension = [&](int spacing) { return (config.extension + spacing - 1) / spacing; };
    if (h == 0) {  // the finest lattice within max_nodes
      const double n = cells.empty() ? map.num_water() : double(cells.size());
      h = std::max(1, int(std::floor(std::sqrt(n / config.max_nodes))));
      while ((grid = node_grid(map, covered, h, extension(h))).nodes.size() > std::size_t(config.max_nodes)) ++h;
    } else {
      grid = node_grid(map, covered, h, extension(h));
    }
    const bool absorbing = config.edge == GmrfEdge::kAbsorbing;
    q = lattice_pattern(grid, config.alpha, absorbing);
    m = lattice_pattern(grid, 1, absorbing);
    cholmod_start(&c);
    c.print = 0;
    c.supernodal = config.update == GmrfUpdate::kUpdown ? CHOLMOD_SIMPLICIAL : CHOLMOD_SUPERNODAL;
    c.final_ll = config.update == GmrfUpdate::kUpdown ? 0 : 1;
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

  int nodes() const { return static_cast<int>(grid.nodes.size()); }
  bool is_covered(int w) const { return covered.empty() || covered[w]; }
  /// f(node, weight) for the nodes of a covered water cell.
  template <class F>
  void weights(Cell cell, F&& f) const {
    corners(cell, grid.h, [&](int i, int j, double w) { f(grid.at(i, j), w); });
  }
  /// Position of the lower entry (row, col), row >= col, in a pattern's value arrays.
  static int entry(const Pattern& pt, int row, int col) {
    for (int e = pt.p[col]; e < pt.p[col + 1]; ++e)
      if (pt.i[e] == row) return e;
    throw std::logic_error("Gmrf: an observation's node pair is not on the precision's pattern");
  }

  cholmod_sparse* make(const Pattern& pt) {
    const std::size_t n = pt.p.size() - 1;
    cholmod_sparse* s = cholmod_allocate_sparse(n, n, pt.i.size(), 1, 1, -1, CHOLMOD_REAL, &c);
    if (!s) throw std::runtime_error("Gmrf: CHOLMOD allocation failed");
    std::copy(pt.p.begin(), pt.p.end(), static_cast<int*>(s->p));
    std::copy(pt.i.begin(), pt.i.end(), static_cast<int*>(s->i));
    return s;
  }
};

double Gmrf::unit_tau(double range, int alpha) {
  return lattice_variance(kappa_of(range, alpha), alpha);
}

Gmrf::Gmrf(const LakeMap& map, GmrfConfig config, const std::vector<int>& cells)
    : config_(config),
      map_(&map),
      n_cells_(map.num_water()),
      range_(config.range),
      variance_(config.variance) {
  auto problems = config_.validate();
  if (!problems.empty()) throw std::invalid_argument("GmrfConfig: " + join_problems(problems));
  obs_of_cell_.assign(n_cells_, -1);
  impl_ = std::make_unique<Impl>(map, config_, cells);
}

Gmrf::~Gmrf() = default;
Gmrf::Gmrf(Gmrf&&) noexcept = default;
Gmrf& Gmrf::operator=(Gmrf&&) noexcept = default;

int Gmrf::num_nodes() const { return impl_->nodes(); }
int Gmrf::mesh_spacing() const { return impl_->grid.h; }
bool Gmrf::covers(int cell) const { return impl_->is_covered(cell); }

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
  if (!im.is_covered(cell)) return false;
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
    // P + a a^T / r, a the cell's bilinear weights, in the factor's order (sorted rows).
    std::vector<std::pair<int, double>> col;
    im.weights(map_->water_cells()[cell], [&](int node, double w) {
      col.emplace_back(im.iperm[node], w * std::sqrt(config_.variance / config_.noise));
    });
    std::sort(col.begin(), col.end());
    cholmod_sparse* cs =
        cholmod_allocate_sparse(im.nodes(), 1, col.size(), 1, 1, 0, CHOLMOD_REAL, &im.c);
    static_cast<int*>(cs->p)[0] = 0;
    static_cast<int*>(cs->p)[1] = static_cast<int>(col.size());
    for (std::size_t k = 0; k < col.size(); ++k) {
      static_cast<int*>(cs->i)[k] = col[k].first;
      static_cast<double*>(cs->x)[k] = col[k].second;
    }
    im.valid = cholmod_updown(1, cs, im.l, &im.c) != 0 && im.c.status == CHOLMOD_OK;
    cholmod_free_sparse(&cs, &im.c);
  } else {
    im.valid = false;
  }
  return true;
}

void Gmrf::precision_values(double range, double* x) const {
  const Impl& im = *impl_;
  const double kappa = kappa_of(range / im.grid.h, config_.alpha);
  const double tau = unit_tau(range / im.grid.h, config_.alpha);
  const double r = config_.noise / config_.variance;
  pattern_values(im.q, kappa * kappa, edge_coefficient(config_.edge, kappa), tau, x);
  // + A^T A / r: each sampled cell's node pairs (lower entries).
  int nodes[4];
  double ws[4];
  for (int cell : obs_cell_) {
    int k = 0;
    im.weights(map_->water_cells()[cell], [&](int node, double w) { nodes[k] = node, ws[k++] = w; });
    for (int s = 0; s < k; ++s)
      for (int t = 0; t < k; ++t)
        if (nodes[t] >= nodes[s]) x[Impl::entry(im.q, nodes[t], nodes[s])] += ws[s] * ws[t] / r;
  }
}

bool Gmrf::solve_mean() {
  Impl& im = *impl_;
  const double r = config_.noise / config_.variance;
  // Posterior mean on the nodes mu = P^-1 A^T y / r.
  cholmod_dense* b = cholmod_zeros(im.nodes(), 1, CHOLMOD_REAL, &im.c);
  if (!b) return false;
  double* bx = static_cast<double*>(b->x);
  for (int k = 0; k < size(); ++k)
    im.weights(map_->water_cells()[obs_cell_[k]],
               [&](int node, double w) { bx[node] += w * obs_value_[k] / r; });
  cholmod_dense* mu = cholmod_solve(CHOLMOD_A, im.l, b, &im.c);
  cholmod_free_dense(&b, &im.c);
  if (!mu) return false;
  const double* mx = static_cast<const double*>(mu->x);
  im.mean.assign(mx, mx + im.nodes());
  cholmod_free_dense(&mu, &im.c);
  im.mean_valid = true;
  return true;
}

double Gmrf::mean_at(int cell) const {
  const Impl& im = *impl_;
  if (!im.is_covered(cell)) return 0.0;
  double s = 0.0;
  im.weights(map_->water_cells()[cell], [&](int node, double w) { s += w * im.mean[node]; });
  return s;
}

bool Gmrf::factorise(double range, double* lml, double* variance) {
  Impl& im = *impl_;
  const double kappa = kappa_of(range / im.grid.h, config_.alpha), k2 = kappa * kappa;
  const double tau = unit_tau(range / im.grid.h, config_.alpha);
  const double r = config_.noise / config_.variance;
  precision_values(range, static_cast<double*>(im.a->x));
  im.valid = im.mean_valid = im.sd_valid = false;
  if (!cholmod_factorize(im.a, im.l, &im.c) || im.c.status != CHOLMOD_OK) return false;
  im.valid = true;
  if (!solve_mean()) return false;
  if (!lml && !variance) return true;
  const int n = size();
  // q = y^T (C_A + r I)^-1 y = y^T (y - A mu) / r  (Woodbury).
  double q = 0.0;
  for (int k = 0; k < n; ++k) q += obs_value_[k] * (obs_value_[k] - mean_at(obs_cell_[k])) / r;
  double s2 = config_.variance;
  if (config_.fit_variance && n > 0)
    s2 = std::clamp(q / n, config_.variance_min, config_.variance_max);
  if (variance) *variance = s2;
  if (lml) {
    // log|C_A + r I| = n log r + log|P| - log|Q1|, log|Q1| = M log tau + alpha log|kappa^2 I + L + c M|
    // (matrix determinant lemma; M nodes).
    double* mx2 = static_cast<double*>(im.mm->x);
    pattern_values(im.m, k2, edge_coefficient(config_.edge, kappa), 1.0, mx2);
    if (!cholmod_factorize(im.mm, im.lm, &im.c) || im.c.status != CHOLMOD_OK) return false;
    const double logdet_q1 = im.nodes() * std::log(tau) + config_.alpha * log_det(im.lm);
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
  if (!im.mean_valid) solve_mean();  // out of memory: mean() leaves the previous values
}

void Gmrf::mean(double* out) {
  ensure_current();
  impl_->mean.resize(impl_->nodes(), 0.0);
  for (int k = 0; k < n_cells_; ++k) out[k] = mean_at(k);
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
    // var(cell) = a^T Sigma a over the cell's nodes; their pairs are neighbours on the lattice,
    // so on the precision's pattern and on the factor's (filled-graph property).
    im.var.assign(n_cells_, 1.0);  // outside the cover: the prior (unit) variance
    const detail::SigmaLookup lookup(v, im.sigma);
    int nodes[4];
    double ws[4];
    for (int cell = 0; cell < n_cells_; ++cell) {
      if (!im.is_covered(cell)) continue;
      int k = 0;
      im.weights(map_->water_cells()[cell], [&](int node, double w) {
        nodes[k] = im.iperm[node], ws[k++] = w;
      });
      double s = 0.0;
      for (int a = 0; a < k; ++a) {
        s += ws[a] * ws[a] * d[nodes[a]];
        for (int b = a + 1; b < k; ++b) s += 2.0 * ws[a] * ws[b] * lookup(nodes[a], nodes[b]);
      }
      im.var[cell] = s;
    }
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
  std::vector<double> x(im.q.i.size());
  precision_values(range_, x.data());
  std::vector<Eigen::Triplet<double>> t;
  for (int j = 0; j < im.nodes(); ++j)
    for (int e = im.q.p[j]; e < im.q.p[j + 1]; ++e) {
      const double v = x[e] / variance_;
      const int i = im.q.i[e];
      t.emplace_back(i, j, v);
      if (i != j) t.emplace_back(j, i, v);
    }
  Eigen::SparseMatrix<double> p(im.nodes(), im.nodes());
  p.setFromTriplets(t.begin(), t.end());
  return p;
}

Eigen::SparseMatrix<double> Gmrf::observation_matrix() const {
  const Impl& im = *impl_;
  std::vector<Eigen::Triplet<double>> t;
  for (int cell = 0; cell < n_cells_; ++cell)
    if (im.is_covered(cell))
      im.weights(map_->water_cells()[cell], [&](int node, double w) { t.emplace_back(cell, node, w); });
  Eigen::SparseMatrix<double> a(n_cells_, im.nodes());
  a.setFromTriplets(t.begin(), t.end());
  return a;
}

}  // namespace aquafel
