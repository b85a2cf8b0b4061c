#pragma once
/// A GP learner over the lake: the server's central model and each zone node's model. It keeps
/// the samples it was given (one value per cell), refits after every sample as the authors' code
/// does, and gives the argmax of mean and std over a region of interest. The model behind it is
/// GpConfig::backend: the dense GaussianProcess (default) or the sparse Gmrf on the water cells;
/// the API is the same for both. With several water parameters (GpConfig::parameters) it keeps
/// one model per parameter, each fitted by ML-II on its own values; maxima, predict_lake(mean,
/// std) and mean_on_lake() are then of the contamination index (parameters.hpp) and the
/// parameter-k overloads give each model. Under the GMRF, length_scale() is range / 2, the RBF
/// length-scale with the same correlation (~0.14) at the Matérn practical range, so the sampling
/// rule (Eq. s) keeps its meaning; the length-scale bounds map to range bounds the same way.
#include <functional>
#include <memory>
#include <vector>

#include "aquafel/core/gp.hpp"
#include "aquafel/core/map.hpp"
#include "aquafel/core/messages.hpp"
#include "aquafel/core/run_result.hpp"

namespace aquafel {

/// A drift estimate: the velocity (cells per unit of mission clock), its log-likelihood gain
/// over no drift and its gains on the search grid (estimate_drift's profile).
struct DriftEstimate {
  Vec2 drift;
  double gain = 0.0;
  std::vector<float> profile;
};

class Learner {
 public:
  /// `region` = water indices whose maxima guide the swarm (empty = the whole lake).
  Learner(const LakeMap& map, GpConfig gp, std::vector<int> region = {});
  ~Learner();
  Learner(Learner&&) noexcept;
  Learner& operator=(Learner&&) noexcept;

  /// Adds a sample and refits (ML-II). Returns the fitted length-scale.
  double add_and_fit(const Sample& s);
  /// Adds without refitting (e.g. exploration data a zone node starts from).
  void add(const Sample& s);
  int num_samples() const;
  int num_parameters() const;
  int num_fits() const { return fits_; }
  int num_evaluations() const { return evaluations_; }
  /// The shortest of the parameters' fitted length-scales (the one of a single parameter).
  double length_scale() const;
  double length_scale(int k) const;  ///< parameter k's
  GpBackend backend() const { return backend_kind_; }
  /// The dense model; throws std::logic_error under the GMRF backend.
  const GaussianProcess& gp() const;

  /// Predicts mean and std on the region and returns their argmax cells (first on ties).
  struct Maxima {
    int max_mean = -1;        ///< water index
    int max_uncertainty = -1; ///< water index
  };
  Maxima update_maxima();
  /// Argmax per sub-region (e.g. per zone) from one prediction over the whole lake.
  std::vector<Maxima> maxima_per_region(const std::vector<std::vector<int>>& regions);
  /// Mean and std of the contamination index on every water cell (one parameter: its own).
  void predict_lake(std::vector<double>& mean, std::vector<double>& stddev);
  /// Parameter k's mean and std on every water cell, and on given water indices.
  void predict_lake(int k, std::vector<double>& mean, std::vector<double>& stddev);
  void predict_cells(int k, const std::vector<int>& cells, std::vector<double>& mean,
                     std::vector<double>& stddev);
  /// The contamination index's mean on every water cell, and parameter k's.
  std::vector<double> mean_on_lake() const;
  std::vector<double> mean_on_lake(int k) const;

  /// Wall seconds of each model refresh: the first prediction (maxima, lake or cells) after new
  /// samples or a fit, i.e. bringing mean and std up to date (GMRF: refactorisation, solve,
  /// selected inversion; dense: the cached triangular solves), one entry per such prediction.
  const std::vector<double>& refresh_seconds() const { return refresh_s_; }
  /// Lattice nodes of the GMRF (0 under the dense GP).
  int model_nodes() const;

  /// Moving pollution (GpConfig::drift_estimate): the drift estimated last (cells per unit of
  /// mission clock; zero otherwise) and its newest sample's clock; the model describes the field
  /// within half a cell of where it is then.
  Vec2 drift() const { return drift_; }
  double drift_gain() const { return drift_gain_; }  ///< its log-likelihood gain over no drift
  double clock() const { return clock_; }
  /// Drift: the model moves on to `clock` (the mission's end: a server whose samples stopped at
  /// the phase switch maps the field where it is at the end). No-op otherwise.
  void advance_to(double clock);
  /// Drift: takes `drift` (with its gain) as its estimate (a federated server's from a zone's)
  /// and rebuilds.
  void impose_drift(Vec2 drift, double gain);
  /// Drift: estimates the drift again over every sample if samples came since the last estimate
  /// (add_and_fit estimates only when they grew by GpConfig::drift_refit_growth; a real-time zone
  /// node's last was from 24 of its 119 samples), and rebuilds with it (one fit; not a sample's,
  /// so num_fits() stays) if it gains kDriftMinGain over the held one on the same samples.
  /// `fresh` (optional): the new estimate, kept or not; with no sample since, the last one
  /// again. The final models call it. True when the drift changed.
  bool refresh_drift(DriftEstimate* fresh = nullptr);
  /// Drift: every sample as taken (empty otherwise).
  const std::vector<Sample>& taken_samples() const { return samples_; }

 private:
  /// Adds to the model; drift: -1, or the fit's evaluations when the sample made it rebuild.
  int add_to_model(const Sample& s);
  /// Drift: every sample again, where the field has carried it by clock_, and one fit (returns
  /// its evaluations).
  int rebuild();
  Sample advected(const Sample& s) const;  ///< where the field has carried s by built_clock_
  void timed(const std::function<void()>& predict);
  class Backend;
  /// One backend's prediction (predict_region or predict_lake), or with several parameters the
  /// contamination index of every backend's.
  void predict_index(void (Backend::*predict)(std::vector<double>&, std::vector<double>&), std::vector<double>& mean,
                     std::vector<double>& sd);
  class DenseBackend;
  class GmrfBackend;
  const LakeMap* map_;
  std::vector<int> region_;
  GpBackend backend_kind_;
  std::vector<std::unique_ptr<Backend>> models_;  ///< one per water parameter
  bool changed_ = true;  ///< samples or a fit since the last prediction
  std::vector<double> refresh_s_;
  int fits_ = 0;
  int evaluations_ = 0;
  GpConfig gp_;
  std::vector<Sample> samples_;  ///< drift: every sample as taken
  Vec2 drift_;
  double drift_gain_ = 0.0;
  DriftEstimate latest_;  ///< the last estimate_drift over the samples, taken or not
  double clock_ = 0.0;
  double built_clock_ = 0.0;     ///< the clock the model describes (its last rebuild)
  std::size_t drift_at_ = 0;     ///< samples at the last drift estimate
};

/// The drift of a frozen field advected at a constant velocity v (the space-time covariance
/// k((x,t),(x',t')) = k_s(x - v t, x' - v t'), k_s the dense GP's RBF): the v of a grid of
/// speeds in [0, drift_max] x headings whose samples, each moved by v (T - t) to the newest clock
/// T (continuous positions), have the largest log marginal likelihood at `length_scale`, with a
/// noise variance of at least kDriftNoise, refined by a compass search in speed and heading from
/// each of the kDriftStarts best grid points; zero unless it gains kDriftMinGain. The newest kDriftSamples only. Fewer than 4,
/// or all at one clock: zero. `lml_gain` (optional): the chosen v's gain over v = 0.
/// `profile` (optional): the gain over v = 0 at every point of the grid, in drift_grid_velocity's
/// order (empty when there is no estimate): a learner's evidence, which fuse_drift adds up.
constexpr std::size_t kDriftSamples = 400;
constexpr double kDriftNoise = 1e-5;
constexpr std::size_t kDriftStarts = 3;        ///< compass searches, from the best grid points
constexpr int kDriftSearchEvaluations = 64;    ///< likelihoods per compass search, at most
/// The least log-likelihood gain over v = 0 for a drift: chi-square(2 d.o.f.) at 1 % over 2.
constexpr double kDriftMinGain = 4.61;
/// A drift-aware learner's least noise variance once it has a drift (Learner::rebuild).
constexpr double kDriftLearnNoise = 1e-3;
Vec2 estimate_drift(const std::vector<Sample>& samples, const GpConfig& gp, double length_scale,
                    double* lml_gain = nullptr, std::vector<float>* profile = nullptr);

/// The search grid's size (drift_speeds x drift_headings) and its point `i` (speed-major: speed
/// (i / headings + 1) * drift_max / drift_speeds, heading (i % headings) * 360 / headings degrees).
std::size_t drift_grid_size(const GpConfig& gp);
Vec2 drift_grid_velocity(const GpConfig& gp, std::size_t i);

/// One learner's drift evidence: its (refined) estimate, that estimate's gain and its grid profile.
struct DriftEvidence {
  Vec2 drift;
  double gain = 0.0;
  const std::vector<float>* profile = nullptr;
};

/// A current common to learners that saw different samples (federated: each zone node saw the
/// exploration and its zone). The likelihood's peak is narrower than the search grid's step, so
/// the refined estimates carry the value and the grid profiles the disagreement: each estimate
/// (and the summed profiles' best grid point) is a candidate; learners whose estimate lies within
/// half a grid step (in speed) of it agree and add their gains, each other learner adds its
/// profile's largest gain on the grid cell around the candidate (what its samples cannot rule
/// out; 0 at v = 0). The best-scoring candidate wins if its score reaches kDriftMinGain; its value
/// is the gain-weighted mean of the agreeing estimates (none: the candidate itself). Learners
/// whose profile is not the grid's size are left out. `gain` (optional): the winner's score.
Vec2 fuse_drift(const GpConfig& gp, const std::vector<DriftEvidence>& evidence, double* gain = nullptr);

/// One zone's drift: estimate_drift over the samples taken on the zone's cells (`zone_of` per
/// water index, as ActionZones::zone_of). The zone node and the server (centralized) both use it.
Vec2 zone_drift(const LakeMap& map, const std::vector<Sample>& samples, const std::vector<int>& zone_of, int zone,
                const GpConfig& gp, double length_scale, double* lml_gain = nullptr);

/// The model of a sample set fitted once, on every water cell: a whole-lake Learner given the
/// samples in order with one fit after the last. q8-delta's reference (model_encoding.hpp): the
/// server (its exploration samples) and each zone node (the same samples, its exploration data)
/// compute it with this one function, so both sides hold the same values bit for bit. One map
/// per water parameter.
void exploration_model(const LakeMap& map, const GpConfig& gp, const std::vector<Sample>& samples,
                       std::vector<std::vector<double>>& mean, std::vector<std::vector<double>>& stddev);

/// The monotonic clock (seconds) learners time their refreshes with (refresh_seconds). The core
/// reads no clock of its own: the edges set it (common/io does at start-up); unset, refreshes
/// are not timed.
void set_learner_clock(double (*now_s)());

/// Size and refresh times of the first learner (the central one) with the refreshes of all.
ModelStats model_stats(const LakeMap& map, const std::vector<const Learner*>& learners);

}  // namespace aquafel
