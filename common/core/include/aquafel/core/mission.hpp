#pragma once
/// Mission configuration: planner, profile-derived parameters, distances. Units: cells (one cell
/// = map cell size, 100 m on the Ypacarai maps) and PSO iterations.
#include <cstdint>
#include <string>
#include <vector>

#include "aquafel/core/fusion.hpp"
#include "aquafel/core/gp.hpp"
#include "aquafel/core/water_keeper.hpp"
#include "aquafel/core/zones.hpp"

namespace aquafel {

enum class Planner {
  kLawnmower,
  kClassicPso,
  kEgpsoExplore,
  kEgpsoExploit,
  kEpsilonGreedy,
  kAquafelFederated,
  kAquafelCentralized,
};
const std::vector<Planner>& all_planners();
const char* to_string(Planner p);
bool parse_planner(const std::string& s, Planner* out);

/// Named parameter sets. reference = the authors' code as run for the paper (REFERENCE §3-§9);
/// paper = the paper's text where it differs (lambda, c4, epsilon schedule); improved = this
/// project's defaults (see docs/profiles.md). None contains the authors' accidental bugs.
enum class Profile { kReference, kPaper, kImproved };
const char* to_string(Profile p);
bool parse_profile(const std::string& s, Profile* out);

/// PSO acceleration coefficients of Eq. egpsovel: pbest, gbest, max uncertainty, max mean.
struct Coefficients {
  double c1 = 0, c2 = 0, c3 = 0, c4 = 0;
};

/// Epsilon-greedy schedule on the leading vehicle's distance d (cells), evaluated once per
/// phase-check interval: eps = start if d <= d0, end if d >= df, else eps_prev - delta.
struct EpsilonSchedule {
  double d0 = 50.0, df = 100.0, delta = 0.18, start = 0.95, end = 0.05;
};

/// How the swarm best of an action zone is chosen during exploitation.
enum class ZoneBestRule {
  kBestCurrentMember,  ///< authors' code: pbest of the member with the highest current reading
  kBestPersonalBest,   ///< paper's text: best position among the members' personal bests
};

/// When the fleet takes samples.
enum class SamplingRule {
  kFleetMean,   ///< authors' code: every vehicle, when the fleet's mean distance since the last
                ///< event >= lambda * min(latest length-scales)
  kPerVehicle,  ///< each vehicle when its own distance since its last sample >= lambda * l
};

struct MissionConfig {
  Planner planner = Planner::kAquafelFederated;
  Profile profile = Profile::kReference;
  int vehicles = 4;
  std::vector<Vec2> starts;            ///< empty = default_starts(vehicles), projected to water
  double exploration_distance = 100.0; ///< cells (AquaFeL phase 1)
  double total_distance = 200.0;       ///< cells (budget per vehicle, phases included)
  double lambda = 0.375;               ///< Eq. s: sample spacing = lambda * length-scale
  SamplingRule sampling = SamplingRule::kFleetMean;
  double vmax = 3.0;                   ///< velocity clamp per axis, cells per iteration
  double inertia = 1.0;                ///< w of Eq. egpsovel
  double check_interval = 10.0;        ///< phase checks every this much mean fleet travel (cells)
  bool stuck_leader_stop = true;       ///< a check interval ends if the leader did not move
  bool clip_to_budget = false;         ///< vehicles stop exactly at total_distance
  /// No step crosses land: a step that would cross it goes round instead (WaterKeeper::around_land).
  /// false = the authors' motion, whose row-shift projection can carry a vehicle across a
  /// peninsula or an island.
  bool keep_off_land = true;
  /// When the swarm pulls a vehicle across an island, it steps along the shortest safe route
  /// round the island instead (the authors' projection leaves it on the near shore).
  bool route_round_islands = false;
  Coefficients classic{2.0, 2.0, 0.0, 0.0};
  Coefficients explore{2.0187, 0.0, 3.2697, 0.0};
  Coefficients exploit{3.6845, 1.5614, 0.0, 3.1262};
  /// AquaFeL exploitation: once a zone sample lies within `peak_pin_radius` cells of the zone's
  /// estimated peak, the sub-swarm takes the exploration c1, c2, c3 (toward the zone's most
  /// uncertain cell) with the exploitation c4 and maps its zone (zone_coefficients).
  bool zone_map_after_peak = false;
  double peak_pin_radius = 1.0;  ///< cells
  /// AquaFeL exploitation: until a zone sample lies within `peak_pin_radius` of the zone's
  /// estimated peak, the sub-swarm's memory coefficients c1 (personal best) and c2 (zone best)
  /// are scaled by this; 1 is the authors' exploitation. A lone vehicle whose best reading lies
  /// away from the estimated peak otherwise settles between the two attractors and never
  /// samples the peak (2 vehicles, paper truth 1000007).
  double seek_memory_weight = 1.0;
  /// AquaFeL: with fewer action zones than vehicles, each zone gets one vehicle (the nearest, in
  /// priority order) and the spare ones go on exploring the lake under the server's guidance,
  /// their samples learned by the central model (a peak the exploration missed is found; the
  /// paper doubles vehicles up in the zones).
  bool spare_vehicles_explore = false;
  EpsilonSchedule epsilon;
  ZoneConfig zones;
  ZoneBestRule zone_best = ZoneBestRule::kBestCurrentMember;
  /// Personal bests restricted to the vehicle's zone from the phase switch on (sub-swarms
  /// exploit their own zone, paper §"Exploitation of action zones").
  bool zone_memory = true;
  /// Swarm targets (max mean, max uncertainty) only among safe cells, which vehicles can reach.
  bool targets_in_safe_area = false;
  /// Each vehicle gets its own uncertainty target: the highest-std safe cells at least
  /// `target_separation` cells apart, matched to the nearest vehicles (improved exploration).
  bool spread_uncertainty_targets = false;
  double target_separation = 20.0;
  /// Spread targets of spare vehicles (after the switch, `spare_vehicles_explore`): chosen pair
  /// by pair by std - cost x (highest std) x distance / map diagonal instead of the highest std
  /// (0: the highest-std cells, matched to the nearest vehicles). With 0 a spare beside an
  /// unexplored inlet was sent across the lake to a shore cell of about the same std.
  double spare_target_travel_cost = 0.0;
  /// A spare vehicle keeps its target until it is within half the target separation of it or
  /// the target's std falls below this fraction of the highest (0: re-chosen at every update,
  /// and a spare's target swapped every few iterations as the stds changed).
  double spare_target_commit = 0.0;
  FusionMode fusion = FusionMode::kReplace;
  bool zone_models_whole_lake = false;  ///< zone nodes report their model on every water cell
  /// How zone models travel (scenario mission.model_encoding): f32 (float32 mean/std, the former
  /// default), f16, q8, q8-delta, p8-delta, f64, each optionally "+deflate" (model_encoding.hpp).
  /// The zone node applies the encoding's loss, so every transport delivers the same values.
  /// Default p8-delta+deflate: 4.4-16x smaller than f32 at no lake-MSE cost, and no peak-error
  /// cost where q8-delta's step cost 13 % (docs/benchmarks.md, "Compact zone models").
  ModelCoding model_coding{ModelEncoding::kP8Delta, true};
  ProjectionConfig projection;
  GpConfig gp;
  double lawnmower_step = 2.0;         ///< cells per iteration (lane spacing)
  /// Safety cap: the mission ends after this many PSO iterations even when no vehicle reached
  /// its budget (a fleet that cannot move any more).
  int max_iterations = 100000;
  /// The sensor's plausible range (scenario sensor.range): samples outside it are refused.
  bool sensor_range_set = false;
  double sensor_range_lo = 0.0, sensor_range_hi = 0.0;
  /// The authors' lawnmower records its first sample at the first lane step's cell (§9).
  bool lawnmower_first_sample_shifted = true;
  std::uint64_t seed = 1;
  /// The authors' single random stream (Python's MT19937 seeded with `seed`, REFERENCE §3, §5)
  /// instead of one independent stream per vehicle; see StreamConfig.
  bool fleet_stream = true;
  /// Record the estimate's lake MSE when the leading vehicle first reaches these distances (cells).
  std::vector<double> checkpoints;

  bool two_phase() const {
    return planner == Planner::kAquafelFederated || planner == Planner::kAquafelCentralized;
  }
  bool federated() const { return planner == Planner::kAquafelFederated; }
  /// Every problem at once; empty when valid.
  std::vector<std::string> validate() const;
};

/// The parameter set of a profile for a planner and fleet size (lake length in cells for the
/// zone radius, 100 cells = 10 km for Ypacarai).
MissionConfig make_mission(Planner planner, Profile profile, int vehicles, double lake_length_cells);

/// The authors' start table (cells): (8,56) (37,16) (78,81) (74,124) (20,40) (32,92) (64,60)
/// (52,10) (91,113) (49,51); more vehicles wrap around with an offset.
std::vector<Vec2> default_starts(int vehicles);

}  // namespace aquafel
