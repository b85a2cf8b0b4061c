#pragma once
/// The central-server role: mission phases, the central GP (exploration, single-phase planners,
/// centralized exploitation), the sampling rule, action zones, assignment and the final merge.
///
/// Lock-step protocol (the same for the in-process simulator and the DDS service):
///   start(initial states)            -> Step::kSample (the initial positions are sampled)
///   after kSample: deliver samples (to the server or, federated in exploitation, to the zone
///     nodes), give the nodes' FitReports to on_fit_report(), then after_sampling() -> next Step
///   after kMove:   after_move(states of all vehicles) -> next Step
///   kSwitch:       zone_plan() is valid; nodes get it; then the server continues with kMove
///   kFinish:       final_map() after the zone models (federated) were given to on_zone_model().
#include <memory>
#include <random>
#include <set>
#include <vector>

#include "aquafel/core/admission.hpp"
#include "aquafel/core/fusion.hpp"
#include "aquafel/core/learner.hpp"
#include "aquafel/core/messages.hpp"
#include "aquafel/core/swarm_guide.hpp"

namespace aquafel {

enum class Step { kMove, kSample, kSwitch, kFinish };

/// Why a sample cannot be learned from ("" = valid): unknown vehicle, non-finite value or
/// position, a position off the lake, or not one value per water parameter (`parameters`).
/// Shared by the server and the zone nodes.
std::string check_sample(const LakeMap& map, int vehicles, const Sample& s, int parameters = 1);
/// As check_sample, with the reason key (aquafel/core/admission.hpp): {"", ""} when valid.
std::pair<std::string, std::string> classify_sample(const LakeMap& map, int vehicles, const Sample& s,
                                                    int parameters = 1);
enum class Phase { kExploration, kExploitation, kDone };

class MissionServer {
 public:
  MissionServer(const LakeMap& map, const MissionConfig& config);

  Step start(const std::vector<VehicleState>& initial);
  /// Vehicles that must sample in the current kSample step.
  const std::vector<int>& sampling_vehicles() const { return to_sample_; }
  /// Learner of a vehicle's sample: -1 = the server, k = zone node k.
  int learner_of(int vehicle) const;
  /// A sample for the central model (exploration, single-phase, centralized). Returns false and
  /// changes nothing if it is invalid (NaN value, off the lake, unknown vehicle); see rejected().
  bool on_sample(const Sample& s);
  void on_fit_report(const FitReport& r);
  Step after_sampling();
  Step after_move(const std::vector<VehicleState>& states);
  /// Vehicle states outside a move (after the zone plan reset the personal bests).
  void on_vehicle_states(const std::vector<VehicleState>& states);
  /// The vehicles the server has declared lost (distributed runs; none in process). The check
  /// interval and the stuck-leader rule follow the rest of the fleet: a lost vehicle stops
  /// moving, which is neither a stuck leader nor the fleet's progress.
  void set_lost(const std::set<int>& lost) { lost_ = lost; }

  // ---- Real-time (asynchronous) use: no ticks; the edge calls these as messages arrive. ----
  /// One vehicle's latest state: odometry, fleet best (exploration) or zone bests (centralized).
  void on_state(const VehicleState& s);
  /// Recomputes the guidance of the swarms the server leads (after on_sample()).
  void refresh_guidance() { update_central_guidance(); }
  /// Exploration is over once any vehicle reached the exploration distance (AquaFeL only).
  bool exploration_over() const;
  /// Switches to exploitation now (zones, assignment, zone guidance): the plan is zone_plan().
  void begin_exploitation();
  /// Every vehicle reported that it reached its budget (VehicleState::done).
  bool all_done() const;

  Phase phase() const { return phase_; }
  const ZonePlan& zone_plan() const { return plan_; }
  /// Exploration: the best reading any vehicle reported and where (the fleet's PSO gbest).
  const FleetBest& fleet_best() const { return fleet_best_; }
  /// Guidance of the swarms the server leads (fleet, or zones in centralized exploitation).
  const std::vector<Guidance>& guidance() const { return guidance_; }
  /// Guidance a vehicle should follow when the server leads its swarm (nullptr otherwise).
  const Guidance* guidance_for(int vehicle) const;
  /// Exploitation: a live vehicle has no zone (MissionConfig::spare_vehicles_explore), so the
  /// server goes on leading the fleet's exploration swarm.
  bool has_spare_vehicles() const;
  /// Exploration samples in arrival order (what zone nodes start from).
  /// Moving pollution: each zone's drift (cells per unit of mission clock): the zone model's
  /// (federated), else zone_drift over the central samples. Empty without model.drift.
  std::vector<Vec2> zone_drifts();
  /// Federated, moving pollution: the zone nodes' evidence for the lake's current (the zone
  /// models that carry a likelihood profile), in zone order.
  std::vector<CurrentEvidence> current_evidence() const;
  const std::vector<Sample>& central_samples() const { return central_samples_; }

  /// A zone node's model (replaces the zone's previous one). A relative (q8-delta, p8-delta)
  /// model gets the exploration model, computed as the zone nodes do (exploration_model), added back.
  void on_zone_model(const ZoneModel& m);
  /// A p8-delta model as the DDS edge delivers it (codes, no values): its values, decoded on
  /// this mission's map. Empty when done (or nothing to decode), else what is wrong with it.
  std::string decode_codes(ZoneModel& m) const;
  /// The final water-quality map (mean, std on every water cell) of the first water parameter,
  /// and with several parameters each one's (final_maps: index k = parameter k).
  void final_map(std::vector<double>& mean, std::vector<double>& stddev);
  void final_maps(std::vector<std::vector<double>>& mean, std::vector<std::vector<double>>& stddev);
  /// The current estimate's mean on the lake (for checkpoints), fusing the zone models given.
  std::vector<double> current_mean(const std::vector<ZoneModel>& zone_models);

  const Learner& central() const { return *central_; }
  int rejected_samples() const { return rejected_; }
  const std::string& last_rejection() const { return last_rejection_; }
  /// Refused samples by reason key (invalid, implausible).
  const Rejections& rejections() const { return rejections_; }
  std::int64_t tick() const { return tick_; }
  int num_switch_samples() const { return switch_samples_; }
  const std::vector<double>& distances() const { return dist_; }

 private:
  Step checks_after_iteration();
  Step end_check_interval();
  void begin_check_interval();
  void update_central_guidance();
  void switch_phase();
  void update_zone_bests();
  void schedule_sampling();
  double min_length_scale() const;
  std::vector<Vec2> spread_targets(const std::vector<double>& sd);
  SpareTargets spare_targets_;  ///< spare vehicles' targets after the switch

  const LakeMap* map_;
  MissionConfig config_;
  WaterKeeper keeper_;
  std::vector<int> target_cells_;  ///< water indices eligible as swarm targets
  std::vector<std::vector<int>> zone_targets_;  ///< per zone, its cells eligible as targets
  std::vector<std::vector<Vec2>> zone_positions_;  ///< per zone, its samples (centralized exploitation)
  int v_;
  Phase phase_ = Phase::kExploration;
  std::unique_ptr<Learner> central_;
  std::vector<Sample> central_samples_;
  std::vector<VehicleState> states_;
  std::vector<double> dist_;
  std::set<int> lost_;
  /// The live vehicles' leading and mean distance (all vehicles if every one is lost).
  double live_max() const;
  double live_mean() const;
  std::vector<double> ls_;          ///< latest fitted length-scale per vehicle (post_array)
  std::vector<double> last_sample_dist_;
  std::vector<int> to_sample_;
  FleetBest fleet_best_;
  std::vector<Guidance> guidance_;  ///< [0] fleet; [1 + k] zone k (centralized)
  ZonePlan plan_;
  /// The fleet's exploration swarm holds the vehicle: every vehicle while exploring, a spare
  /// one (no zone) after the switch.
  bool leads_fleet(int vehicle) const;
  std::vector<ZoneModel> zone_models_;
  /// q8-delta's reference: exploration_model(central_samples_), for reference_of_ samples.
  std::vector<std::vector<double>> reference_mean_, reference_sd_;  ///< per water parameter
  std::size_t reference_of_ = 0;
  bool has_reference_ = false;
  /// A q8-delta model with the exploration model added back (others unchanged).
  ZoneModel resolved(const ZoneModel& m);
  double last_sample_mean_ = 0.0;
  double interval_start_mean_ = 0.0, interval_start_max_ = 0.0, prev_max_ = 0.0;
  double eps_ = 0.95;
  std::mt19937_64 eps_rng_;
  std::int64_t tick_ = 0;
  int rejected_ = 0;
  std::string last_rejection_;
  Rejections rejections_;
  SampleScreen screen_;
  int switch_samples_ = 0;
  Vec2 max_uncertainty_, max_mean_;
};

}  // namespace aquafel
