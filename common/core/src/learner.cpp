#include "aquafel/core/learner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "aquafel/core/gmrf.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace aquafel {
namespace {
std::vector<Cell> cells_of(const LakeMap& map, const std::vector<int>& idx) {
  std::vector<Cell> out;
  out.reserve(idx.size());
  for (int i : idx) out.push_back(map.water_cells()[i]);
  return out;
}
int argmax(const std::vector<double>& v) {
  int best = 0;
  for (int i = 1; i < static_cast<int>(v.size()); ++i)
    if (v[i] > v[best]) best = i;
  return best;
}
}  // namespace

/// The model behind a Learner. Region predictions are on the learner's region (the lake if empty).
class Learner::Backend {
 public:
  virtual ~Backend() = default;
  virtual void add(const Sample& s, double value) = 0;
  virtual int fit() = 0;  ///< returns the likelihood evaluations
  virtual int size() const = 0;
  virtual double length_scale() const = 0;
  virtual void predict_region(std::vector<double>& mean, std::vector<double>& sd) = 0;
  virtual void predict_lake(std::vector<double>& mean, std::vector<double>& sd) = 0;
  virtual void predict_cells(const std::vector<int>& cells, std::vector<double>& mean,
                             std::vector<double>& sd) = 0;
  virtual std::vector<double> mean_on_lake() const = 0;
  virtual const GaussianProcess* dense() const { return nullptr; }
  virtual int nodes() const { return 0; }
};

/// The dense GaussianProcess with cached queries on the region and the lake.
class Learner::DenseBackend final : public Learner::Backend {
 public:
  DenseBackend(const LakeMap& map, const GpConfig& gp, const std::vector<int>& region)
      : map_(&map),
        gp_(gp),
        whole_lake_(region.empty()),
        region_query_(cells_of(map, region)),
        lake_query_(map.water_cells()) {}
  void add(const Sample& s, double value) override { gp_.add(s.cell(), value); }
  int fit() override { return gp_.fit().evaluations; }
  int size() const override { return gp_.size(); }
  double length_scale() const override { return gp_.length_scale(); }
  void predict_region(std::vector<double>& mean, std::vector<double>& sd) override {
    GpQuery& q = whole_lake_ ? lake_query_ : region_query_;
    mean.resize(q.size());
    sd.resize(q.size());
    gp_.predict(q, mean.data(), sd.data());
  }
  void predict_lake(std::vector<double>& mean, std::vector<double>& sd) override {
    mean.resize(lake_query_.size());
    sd.resize(lake_query_.size());
    gp_.predict(lake_query_, mean.data(), sd.data());
  }
  void predict_cells(const std::vector<int>& cells, std::vector<double>& mean,
                     std::vector<double>& sd) override {
    GpQuery q(cells_of(*map_, cells));
    mean.resize(q.size());
    sd.resize(q.size());
    gp_.predict(q, mean.data(), sd.data());
  }
  std::vector<double> mean_on_lake() const override {
    std::vector<double> mean(map_->num_water());
    gp_.predict_mean(map_->water_cells(), mean.data());
    return mean;
  }
  const GaussianProcess* dense() const override { return &gp_; }

 private:
  const LakeMap* map_;
  GaussianProcess gp_;
  bool whole_lake_;
  GpQuery region_query_;
  GpQuery lake_query_;
};

/// The GMRF on every water cell: one solve (mean) and one selected inversion (std) per change,
/// cached; region and cell predictions are read from the lake's.
class Learner::GmrfBackend final : public Learner::Backend {
 public:
  GmrfBackend(const LakeMap& map, const GpConfig& gp, const std::vector<int>& region)
      : map_(&map),
        region_(region),
        refit_growth_(gp.gmrf_refit_growth),
        ls_min_(gp.length_scale_min),
        ls_max_(gp.length_scale_max),
        gmrf_(map, gmrf_config(gp), cover(map, gp, region)) {}
  void add(const Sample& s, double value) override {
    gmrf_.add(water_index(s.cell()), value);
    sd_valid_ = false;
  }
  int fit() override {
    sd_valid_ = false;
    // Schedule: after the first fit, refit when the samples grew by the factor 1 + g and by at
    // least 1/g samples (small n would otherwise refit at almost every sample: on 616k cells a
    // fit is 5-10 s, and several in one sampling event stalled a distributed server's loop).
    if (refit_growth_ > 0 && fitted_at_ > 0 &&
        (gmrf_.size() < fitted_at_ * (1.0 + refit_growth_) ||
         gmrf_.size() < fitted_at_ + std::ceil(1.0 / refit_growth_)))
      return 0;
    fitted_at_ = gmrf_.size();
    return gmrf_.fit().evaluations;
  }
  int size() const override { return gmrf_.size(); }
  int nodes() const override { return gmrf_.num_nodes(); }
  /// range / 2 within the length-scale bounds (the sampling rule's; the range may go further).
  double length_scale() const override {
    return std::clamp(0.5 * gmrf_.range(), ls_min_, ls_max_);
  }
  void predict_region(std::vector<double>& mean, std::vector<double>& sd) override {
    if (region_.empty()) return predict_lake(mean, sd);
    predict_cells(region_, mean, sd);
  }
  void predict_lake(std::vector<double>& mean, std::vector<double>& sd) override {
    refresh();
    mean = mean_;
    sd = sd_;
  }
  void predict_cells(const std::vector<int>& cells, std::vector<double>& mean,
                     std::vector<double>& sd) override {
    refresh();
    mean.resize(cells.size());
    sd.resize(cells.size());
    for (std::size_t k = 0; k < cells.size(); ++k) {
      mean[k] = mean_[cells[k]];
      sd[k] = sd_[cells[k]];
    }
  }
  std::vector<double> mean_on_lake() const override {
    std::vector<double> mean(map_->num_water());
    gmrf_.mean(mean.data());
    return mean;
  }

 private:
  static GmrfConfig gmrf_config(const GpConfig& gp) {
    GmrfConfig c;
    c.range = 2.0 * gp.length_scale;
    c.range_min = 2.0 * gp.length_scale_min;
    c.range_max = gp.gmrf_range_max > 0 ? gp.gmrf_range_max : 4.0 * gp.length_scale_max;
    c.variance = gp.signal_variance;
    c.variance_min = 1e-2 * gp.signal_variance;
    c.variance_max = 1e2 * gp.signal_variance;
    c.noise = gp.noise;
    c.optimise = gp.optimise;
    c.alpha = gp.gmrf_alpha;
    c.mesh_spacing = gp.gmrf_mesh_spacing;
    c.max_nodes = gp.gmrf_max_nodes;
    c.extension = gp.gmrf_extension;
    c.edge = gp.gmrf_edge;
    return c;
  }
  /// The cells a zone's field covers: on a lake larger than the node budget, the region and
  /// the water within length_scale_max cells of it (4-neighbour steps); else the whole lake.
  static std::vector<int> cover(const LakeMap& map, const GpConfig& gp,
                                const std::vector<int>& region) {
    if (region.empty() || map.num_water() <= gp.gmrf_max_nodes) return {};
    std::vector<int> dist(map.num_water(), -1), out;
    std::vector<int> frontier = region;
    for (int w : region) dist[w] = 0;
    const int margin = static_cast<int>(std::ceil(gp.length_scale_max));
    for (int d = 0; d < margin && !frontier.empty(); ++d) {
      std::vector<int> next;
      for (int w : frontier) {
        const Cell c = map.water_cells()[w];
        for (Cell n : {Cell{c.x - 1, c.y}, Cell{c.x + 1, c.y}, Cell{c.x, c.y - 1}, Cell{c.x, c.y + 1}}) {
          const int k = map.water_index(n);
          if (k >= 0 && dist[k] < 0) dist[k] = d + 1, next.push_back(k);
        }
      }
      frontier.swap(next);
    }
    for (int w = 0; w < map.num_water(); ++w)
      if (dist[w] >= 0) out.push_back(w);
    return out;
  }
  /// Water index of a sample's cell; a cell on land goes to the nearest water cell.
  int water_index(Cell c) const {
    const int w = map_->water_index(c);
    if (w >= 0) return w;
    int best = 0;
    double d = std::numeric_limits<double>::infinity();
    for (int i = 0; i < map_->num_water(); ++i)
      if (distance(map_->water_cells()[i], c) < d)
        d = distance(map_->water_cells()[i], c), best = i;
    return best;
  }
  void refresh() {
    if (sd_valid_) return;
    mean_.resize(map_->num_water());
    sd_.resize(map_->num_water());
    gmrf_.mean(mean_.data());
    gmrf_.stddev(sd_.data());
    sd_valid_ = true;
  }

  const LakeMap* map_;
  std::vector<int> region_;
  double refit_growth_;
  double ls_min_, ls_max_;
  int fitted_at_ = 0;  ///< samples at the last ML-II fit
  mutable Gmrf gmrf_;  ///< caches its factor and mean (hence mutable for mean_on_lake)
  std::vector<double> mean_, sd_;
  bool sd_valid_ = false;
};

Learner::Learner(const LakeMap& map, GpConfig gp, std::vector<int> region)
    : map_(&map), region_(std::move(region)), backend_kind_(gp.backend), gp_(gp) {
  if (gp.drift_estimate && gp.backend != GpBackend::kDense)
    throw std::invalid_argument("Learner: drift estimation needs the dense backend");
  if (gp.drift_estimate && gp.num_parameters() > 1)
    throw std::invalid_argument("Learner: drift estimation takes one water parameter");
  for (int k = 0; k < gp.num_parameters(); ++k) {
    if (gp.backend == GpBackend::kGmrf)
      models_.push_back(std::make_unique<GmrfBackend>(map, gp, region_));
    else
      models_.push_back(std::make_unique<DenseBackend>(map, gp, region_));
  }
}

Learner::~Learner() = default;
Learner::Learner(Learner&&) noexcept = default;
Learner& Learner::operator=(Learner&&) noexcept = default;

int Learner::num_samples() const { return models_[0]->size(); }
int Learner::num_parameters() const { return static_cast<int>(models_.size()); }
double Learner::length_scale() const {
  // The shortest: the sampling rule (Eq. s) spaces samples for the parameter that varies fastest.
  double l = models_[0]->length_scale();
  for (std::size_t k = 1; k < models_.size(); ++k) l = std::min(l, models_[k]->length_scale());
  return l;
}
double Learner::length_scale(int k) const { return models_.at(static_cast<std::size_t>(k))->length_scale(); }

const GaussianProcess& Learner::gp() const {
  const GaussianProcess* g = models_[0]->dense();
  if (!g) throw std::logic_error("Learner::gp(): the GMRF backend has no dense GaussianProcess");
  return *g;
}

int Learner::model_nodes() const { return models_[0]->nodes(); }

namespace {
double (*g_clock)() = nullptr;  // the core has no clock: an edge lends one (set_learner_clock)
}  // namespace

void set_learner_clock(double (*now_s)()) { g_clock = now_s; }

void Learner::timed(const std::function<void()>& predict) {
  if (!changed_) return predict();
  const double t0 = g_clock ? g_clock() : 0.0;
  predict();
  if (g_clock) refresh_s_.push_back(g_clock() - t0);
  changed_ = false;
}

// Drift: the model describes the field at built_clock_, each sample learned where the field has
// carried it by then (p + v (built - t), on its cell). It is rebuilt when the estimate changes
// and when the field has moved half a cell since (a rebuild per new clock was O(n^4) a mission).
Sample Learner::advected(const Sample& s) const {
  Sample moved = s;
  moved.position = s.position + drift_ * (built_clock_ - s.clock);
  return moved;
}

int Learner::add_to_model(const Sample& s) {
  if (!gp_.drift_estimate) {
    for (std::size_t k = 0; k < models_.size(); ++k) models_[k]->add(s, s.value_of(static_cast<int>(k)));
    return -1;
  }
  samples_.push_back(s);
  clock_ = std::max(clock_, s.clock);
  if (drift_.norm() * (clock_ - built_clock_) >= 0.5) return rebuild();
  const Sample moved = advected(s);
  models_[0]->add(moved, moved.value);
  return -1;
}

int Learner::rebuild() {
  built_clock_ = clock_;
  GpConfig g = gp_;
  // Advected samples land on cell centres up to a cell from where the field carried them: a
  // noise floor keeps them from pulling the length-scale to its lower bound.
  if (!(drift_ == Vec2{})) g.noise = std::max(g.noise, kDriftLearnNoise);
  auto fresh = std::make_unique<DenseBackend>(*map_, g, region_);
  for (const Sample& s : samples_) {
    const Sample moved = advected(s);
    fresh->add(moved, moved.value);
  }
  const int evaluations = fresh->fit();
  models_[0] = std::move(fresh);
  return evaluations;
}

void Learner::impose_drift(Vec2 drift, double gain) {
  if (!gp_.drift_estimate || drift == drift_) return;
  drift_ = drift;
  drift_gain_ = gain;
  rebuild();
  changed_ = true;
}

void Learner::advance_to(double clock) {
  if (!gp_.drift_estimate || !(clock > clock_)) return;
  clock_ = clock;
  if (drift_.norm() * (clock_ - built_clock_) >= 0.5) rebuild();
  changed_ = true;
}

void Learner::add(const Sample& s) {
  add_to_model(s);
  changed_ = true;
}

namespace {
double drift_gain_on(const std::vector<Sample>& all, const GpConfig& gp, double length_scale, Vec2 v);
}  // namespace

bool Learner::refresh_drift(DriftEstimate* fresh) {
  // Asked again with no new sample (a repeated FINISH answer): the same estimate as the first
  // time, whether the model took it or not.
  if (!gp_.drift_estimate || samples_.size() < 8 || samples_.size() == drift_at_) {
    if (fresh) *fresh = latest_;
    return false;
  }
  const double ls = models_[0]->length_scale();
  DriftEstimate e;
  e.drift = estimate_drift(samples_, gp_, ls, &e.gain, &e.profile);
  latest_ = e;
  if (fresh) *fresh = e;
  // The held drift on the same samples: replaced only where the new one is clearly better (the
  // likelihood-ratio test of the estimate itself), since a rebuild also moves the fit.
  const double held = drift_gain_on(samples_, gp_, ls, drift_);
  drift_at_ = samples_.size();
  if (e.drift == drift_ || e.gain - held < kDriftMinGain) {
    drift_gain_ = held;
    return false;
  }
  drift_ = e.drift;
  drift_gain_ = e.gain;
  evaluations_ += std::max(0, rebuild());
  changed_ = true;
  return true;
}

double Learner::add_and_fit(const Sample& s) {
  int fitted = add_to_model(s);  // >= 0: a rebuild fitted the model already (its evaluations)
  changed_ = true;
  if (gp_.drift_estimate && samples_.size() >= 8 &&
      static_cast<double>(samples_.size()) >= static_cast<double>(drift_at_) * (1.0 + gp_.drift_refit_growth)) {
    const Vec2 before = drift_;
    latest_.drift = estimate_drift(samples_, gp_, models_[0]->length_scale(), &latest_.gain, &latest_.profile);
    drift_ = latest_.drift;
    drift_gain_ = latest_.gain;
    drift_at_ = samples_.size();
    if (!(drift_ == before)) fitted = rebuild();
  }
  // A rebuild's fit is the one this call would make: ML-II from the initial length-scale on the
  // same samples.
  int evaluations = fitted;
  if (fitted < 0) {
    evaluations = 0;
    for (auto& m : models_) evaluations += m->fit();
  }
  ++fits_;
  evaluations_ += evaluations;
  return length_scale();
}

void Learner::predict_index(void (Backend::*predict)(std::vector<double>&, std::vector<double>&),
                            std::vector<double>& mean, std::vector<double>& sd) {
  if (models_.size() == 1 && gp_.parameters.empty()) return (models_[0].get()->*predict)(mean, sd);
  std::vector<std::vector<double>> m(models_.size()), s(models_.size());
  for (std::size_t k = 0; k < models_.size(); ++k) (models_[k].get()->*predict)(m[k], s[k]);
  index_maps(gp_.parameters, m, s, mean, sd, gp_.index_rule);
}

Learner::Maxima Learner::update_maxima() {
  std::vector<double> mean, sd;
  timed([&] { predict_index(&Backend::predict_region, mean, sd); });
  Maxima m;
  const int a = argmax(mean), b = argmax(sd);
  m.max_mean = region_.empty() ? a : region_[a];
  m.max_uncertainty = region_.empty() ? b : region_[b];
  return m;
}

std::vector<Learner::Maxima> Learner::maxima_per_region(
    const std::vector<std::vector<int>>& regions) {
  std::vector<double> mean, sd;
  predict_lake(mean, sd);
  std::vector<Maxima> out;
  for (const auto& r : regions) {
    Maxima m;
    for (int i : r) {
      if (m.max_mean < 0 || mean[i] > mean[m.max_mean]) m.max_mean = i;
      if (m.max_uncertainty < 0 || sd[i] > sd[m.max_uncertainty]) m.max_uncertainty = i;
    }
    out.push_back(m);
  }
  return out;
}

void Learner::predict_lake(std::vector<double>& mean, std::vector<double>& stddev) {
  timed([&] { predict_index(&Backend::predict_lake, mean, stddev); });
}

void Learner::predict_lake(int k, std::vector<double>& mean, std::vector<double>& stddev) {
  timed([&] { models_.at(static_cast<std::size_t>(k))->predict_lake(mean, stddev); });
}

void Learner::predict_cells(int k, const std::vector<int>& cells, std::vector<double>& mean,
                            std::vector<double>& stddev) {
  if (cells.size() == map_->water_cells().size()) return predict_lake(k, mean, stddev);
  timed([&] { models_.at(static_cast<std::size_t>(k))->predict_cells(cells, mean, stddev); });
}

std::vector<double> Learner::mean_on_lake(int k) const { return models_.at(static_cast<std::size_t>(k))->mean_on_lake(); }

std::vector<double> Learner::mean_on_lake() const {
  if (models_.size() == 1 && gp_.parameters.empty()) return models_[0]->mean_on_lake();
  std::vector<std::vector<double>> m(models_.size()), s(models_.size());
  for (std::size_t k = 0; k < models_.size(); ++k) {
    m[k] = models_[k]->mean_on_lake();
    s[k].assign(m[k].size(), 0.0);
  }
  std::vector<double> mean, sd;
  index_maps(gp_.parameters, m, s, mean, sd, gp_.index_rule);
  return mean;
}

namespace {
// Log marginal likelihood of the samples advected by v to clock T, with the dense GP's kernel: a
// value taken on cell c at clock t is the field at c + v (T - t) at clock T (continuous
// positions from the cell's coordinates, where the learners put a sample: from the sample's own
// position, the field's cells looked like a drift of a fraction of a cell).
double advected_lml(const std::vector<Sample>& samples, Vec2 v, double T, double ls, double s2, double noise) {
  const int n = static_cast<int>(samples.size());
  std::vector<Vec2> q(n);
  for (int i = 0; i < n; ++i) {
    const Cell c = samples[i].cell();
    q[i] = Vec2{double(c.x), double(c.y)} + v * (T - samples[i].clock);
  }
  Eigen::MatrixXd K(n, n);
  const double inv = 1.0 / (2.0 * ls * ls);
  for (int j = 0; j < n; ++j) {
    K(j, j) = s2 + noise;
    for (int i = j + 1; i < n; ++i) {
      const Vec2 d = q[i] - q[j];
      K(i, j) = s2 * std::exp(-(d.x * d.x + d.y * d.y) * inv);
    }
  }
  Eigen::LLT<Eigen::MatrixXd> llt(K);
  if (llt.info() != Eigen::Success) return -std::numeric_limits<double>::infinity();
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) y[i] = samples[i].value;
  const Eigen::VectorXd z = llt.matrixL().solve(y);
  double logdet = 0.0;
  for (int i = 0; i < n; ++i) logdet += std::log(llt.matrixL()(i, i));
  return -0.5 * z.squaredNorm() - logdet - 0.5 * n * std::log(2.0 * M_PI);
}
}  // namespace

std::size_t drift_grid_size(const GpConfig& gp) {
  return static_cast<std::size_t>(std::max(0, gp.drift_speeds)) * static_cast<std::size_t>(std::max(0, gp.drift_headings));
}

namespace {
Vec2 drift_velocity(double speed, double angle) { return Vec2{speed * std::sin(angle), -speed * std::cos(angle)}; }

/// estimate_drift's likelihood: the newest kDriftSamples (O(n^3) per candidate, about 10 ms at
/// n = 400 here), advected to their newest clock, with a noise variance of at least kDriftNoise.
struct DriftScore {
  std::vector<Sample> samples;
  double t_min = 0.0, t_max = 0.0, ls = 0.0, s2 = 0.0, noise = 0.0;
  DriftScore(const std::vector<Sample>& all, const GpConfig& gp, double length_scale)
      : samples(all.begin() + static_cast<std::ptrdiff_t>(all.size() > kDriftSamples ? all.size() - kDriftSamples : 0),
                all.end()),
        ls(length_scale),
        s2(gp.signal_variance),
        noise(std::max(gp.noise, kDriftNoise)) {
    if (samples.empty()) return;
    t_max = t_min = samples.front().clock;
    for (const Sample& s : samples) t_max = std::max(t_max, s.clock), t_min = std::min(t_min, s.clock);
  }
  /// Enough samples, at more than one clock, to tell a drift.
  bool usable() const { return samples.size() >= 4 && t_max > t_min; }
  double operator()(Vec2 v) const { return advected_lml(samples, v, t_max, ls, s2, noise); }
};

/// The log-likelihood gain of drift `v` over no drift (0 where estimate_drift would not estimate).
double drift_gain_on(const std::vector<Sample>& all, const GpConfig& gp, double length_scale, Vec2 v) {
  const DriftScore score(all, gp, length_scale);
  if (!score.usable() || v == Vec2{}) return 0.0;
  return score(v) - score({});
}
}  // namespace

Vec2 drift_grid_velocity(const GpConfig& gp, std::size_t i) {
  const std::size_t h = static_cast<std::size_t>(gp.drift_headings);
  return drift_velocity(gp.drift_max / gp.drift_speeds * static_cast<double>(i / h + 1),
                        2.0 * M_PI / gp.drift_headings * static_cast<double>(i % h));
}

Vec2 estimate_drift(const std::vector<Sample>& all, const GpConfig& gp, double length_scale, double* lml_gain,
                    std::vector<float>* profile) {
  if (lml_gain) *lml_gain = 0.0;
  if (profile) profile->clear();
  const DriftScore score(all, gp, length_scale);
  if (!score.usable()) return {};
  const double still = score({});
  const double ds = gp.drift_max / gp.drift_speeds, da = 2.0 * M_PI / gp.drift_headings;
  struct Point {
    double score, speed, angle;
  };
  std::vector<Point> grid;
  grid.reserve(drift_grid_size(gp));
  if (profile) profile->reserve(drift_grid_size(gp));
  for (int i = 1; i <= gp.drift_speeds; ++i)
    for (int h = 0; h < gp.drift_headings; ++h) {
      const double sc = score(drift_velocity(ds * i, da * h));
      if (profile) profile->push_back(static_cast<float>(std::max(sc - still, -1e30)));
      grid.push_back({sc, ds * i, da * h});
    }
  // The likelihood's peak is narrower than the grid's step (a peak of 9000 above v = 0 falls by
  // some 400 half a step away), so the best grid point is often a neighbour of the peak's: a
  // compass search (3 x 3 in speed and heading, moving while it improves, halving when it does
  // not) from each of the best kDriftStarts grid points, down to 1/16 of the grid's step and
  // within one step of its start (free to roam, searches on data-poor zones found spurious
  // optima at 0.25 m/s).
  const std::size_t starts = std::min<std::size_t>(kDriftStarts, grid.size());
  std::partial_sort(grid.begin(), grid.begin() + static_cast<std::ptrdiff_t>(starts), grid.end(),
                    [](const Point& a, const Point& b) { return a.score > b.score; });
  Point best{still, 0.0, 0.0};
  for (std::size_t k = 0; k < starts; ++k) {
    Point at = grid[k];
    double step_s = ds * 0.5, step_a = da * 0.5;
    for (int evaluations = 0; step_s >= ds / 16.0 && evaluations < kDriftSearchEvaluations;) {
      Point next = at;
      for (int i = -1; i <= 1; ++i)
        for (int h = -1; h <= 1; ++h) {
          const double speed = at.speed + i * step_s, angle = at.angle + h * step_a;
          if ((i == 0 && h == 0) || speed <= 0 || speed > gp.drift_max) continue;
          if (std::fabs(speed - grid[k].speed) > ds || std::fabs(angle - grid[k].angle) > da) continue;
          const double sc = score(drift_velocity(speed, angle));
          ++evaluations;
          if (sc > next.score) next = {sc, speed, angle};
        }
      if (next.score > at.score) {
        at = next;
      } else {
        step_s *= 0.5;
        step_a *= 0.5;
      }
    }
    if (at.score > best.score) best = at;
  }
  if (lml_gain) *lml_gain = best.score - still;
  // A drift only where the data need one: a likelihood-ratio test of v = 0 (2 parameters) at 1 %.
  // On a still field the search found gains up to 3.5 (10 paper truths); a moving one's grow
  // with the samples.
  if (best.score - still < kDriftMinGain) return {};
  return drift_velocity(best.speed, best.angle);
}

Vec2 zone_drift(const LakeMap& map, const std::vector<Sample>& samples, const std::vector<int>& zone_of, int zone,
                const GpConfig& gp, double length_scale, double* lml_gain) {
  std::vector<Sample> in_zone;
  for (const Sample& s : samples) {
    const int w = map.water_index(s.cell());
    if (w >= 0 && w < static_cast<int>(zone_of.size()) && zone_of[w] == zone) in_zone.push_back(s);
  }
  return estimate_drift(in_zone, gp, length_scale, lml_gain);
}

namespace {
/// The largest of `profile`'s gains on the corners of the grid cell (in speed and heading) around
/// `v`; the rings start at v = 0, whose gain is 0 by definition.
double profile_envelope(const GpConfig& gp, const std::vector<float>& profile, Vec2 v) {
  const int S = gp.drift_speeds, H = gp.drift_headings;
  const double ds = gp.drift_max / S, da = 2.0 * M_PI / H;
  double angle = std::atan2(v.x, -v.y);
  if (angle < 0) angle += 2.0 * M_PI;
  const int ring = std::min(S, static_cast<int>(std::floor(v.norm() / ds)));  // beyond drift_max: the outer ring
  const int h = static_cast<int>(std::floor(angle / da)) % H;
  double best = -std::numeric_limits<double>::infinity();
  for (int i : {ring, ring + 1})
    for (int k : {h, (h + 1) % H}) {
      if (i == 0) best = std::max(best, 0.0);
      else if (i <= S) best = std::max(best, static_cast<double>(profile[static_cast<std::size_t>((i - 1) * H + k)]));
    }
  return best;
}
}  // namespace

Vec2 fuse_drift(const GpConfig& gp, const std::vector<DriftEvidence>& evidence, double* gain) {
  if (gain) *gain = 0.0;
  const std::size_t n = drift_grid_size(gp);
  std::vector<const DriftEvidence*> usable;
  for (const DriftEvidence& e : evidence)
    if (e.profile && e.profile->size() == n && n > 0) usable.push_back(&e);
  if (usable.empty()) return {};
  std::vector<double> sum(n, 0.0);
  for (const DriftEvidence* e : usable)
    for (std::size_t i = 0; i < n; ++i) sum[i] += (*e->profile)[i];
  std::vector<Vec2> candidates{drift_grid_velocity(gp, static_cast<std::size_t>(std::max_element(sum.begin(), sum.end()) - sum.begin()))};
  auto estimated = [](const DriftEvidence* e) { return e->drift.norm() > 0.0 && e->gain > 0.0; };
  for (const DriftEvidence* e : usable)
    if (estimated(e)) candidates.push_back(e->drift);
  const double radius = 0.5 * gp.drift_max / gp.drift_speeds;
  double best_score = -std::numeric_limits<double>::infinity();
  Vec2 best;
  for (const Vec2& c : candidates) {
    double score = 0.0, weight = 0.0;
    Vec2 sum_v;
    for (const DriftEvidence* e : usable) {
      if (estimated(e) && (e->drift - c).norm() <= radius) {
        score += e->gain;
        sum_v = sum_v + e->drift * e->gain;
        weight += e->gain;
      } else {
        score += profile_envelope(gp, *e->profile, c);
      }
    }
    if (score > best_score) best_score = score, best = weight > 0.0 ? sum_v * (1.0 / weight) : c;
  }
  if (!(best_score >= kDriftMinGain)) return {};
  if (gain) *gain = best_score;
  return best;
}

void exploration_model(const LakeMap& map, const GpConfig& gp, const std::vector<Sample>& samples,
                       std::vector<std::vector<double>>& mean, std::vector<std::vector<double>>& stddev) {
  Learner l(map, gp);
  for (std::size_t i = 0; i + 1 < samples.size(); ++i) l.add(samples[i]);
  if (!samples.empty()) l.add_and_fit(samples.back());
  mean.assign(l.num_parameters(), {});
  stddev.assign(l.num_parameters(), {});
  for (int k = 0; k < l.num_parameters(); ++k) l.predict_lake(k, mean[k], stddev[k]);
}

ModelStats model_stats(const LakeMap& map, const std::vector<const Learner*>& learners) {
  ModelStats m;
  if (learners.empty()) return m;
  m.backend = to_string(learners.front()->backend());
  m.cells = map.num_water();
  m.nodes = learners.front()->model_nodes();
  m.samples = learners.front()->num_samples();
  std::vector<double> t;
  for (const Learner* l : learners)
    if (l) t.insert(t.end(), l->refresh_seconds().begin(), l->refresh_seconds().end());
  m.refreshes = static_cast<int>(t.size());
  if (!t.empty()) {
    std::sort(t.begin(), t.end());
    m.refresh_s_median = t[t.size() / 2];
    m.refresh_s_max = t.back();
  }
  return m;
}

}  // namespace aquafel
