#pragma once
/// What the roles (vehicle, zone node, server) say to each other. Transport-neutral: the
/// in-process simulator passes these directly, the DDS edge converts them to IDL types.
#include <cstdint>
#include <vector>

#include "aquafel/core/mission.hpp"
#include "aquafel/core/zones.hpp"

namespace aquafel {

/// A vehicle's state after a move (positions in cells, distances in cells).
struct VehicleState {
  int vehicle = -1;
  std::int64_t tick = 0;
  Vec2 position;
  Vec2 velocity;
  double reading = 0.0;  ///< sensor value at the current position (the PSO fitness)
  double distance = 0.0; ///< cumulative distance travelled
  Vec2 pbest;
  double pbest_value = 0.0;
  bool done = false;     ///< reached its budget (clip_to_budget) or told to stop
  int zone = -1;         ///< action zone it exploits (-1 before the zone plan)
  /// Samples in its outbox, not yet acknowledged by their learner (real time: the server makes
  /// the phase switch from the exploration samples once none is in flight; not journaled).
  int unacked = 0;
  /// Real time, federated exploitation: its zone's node has not guided it yet (the server's
  /// interim guidance moves it meanwhile, GuidanceMsg::interim; not journaled).
  bool awaiting_learner = false;
};

/// One water-quality sample. (vehicle, boot, seq) identifies it across restarts.
struct Sample {
  int vehicle = -1;
  std::uint32_t boot = 0;
  std::uint64_t seq = 0;
  std::int64_t tick = 0;
  Vec2 position;   ///< where it was taken
  double value = 0.0;  ///< the first (or only) parameter's reading
  double clock = 0.0;  ///< when: the mission clock (VehicleAgent::clock)
  /// Several parameters (GpConfig::parameters): the readings of parameters 1..K-1.
  std::vector<double> extra;
  double value_of(int k) const { return k == 0 ? value : extra.at(static_cast<std::size_t>(k - 1)); }
  Cell cell() const { return cell_of(position); }
};

/// Targets for a (sub)swarm, from its learner (server for the fleet / centralized zones, zone
/// node in federated exploitation).
struct Guidance {
  int swarm = -1;  ///< -1 = whole fleet, k >= 0 = action zone k
  std::uint64_t version = 0;
  Coefficients coeff;
  double inertia = 1.0;
  Vec2 gbest;
  Vec2 max_uncertainty;
  Vec2 max_mean;
  /// Optional per-vehicle uncertainty targets (index = vehicle id); empty = max_uncertainty.
  std::vector<Vec2> uncertainty_targets;
};

/// Length-scales of a learner's fits in one sampling event, per vehicle whose sample it fitted.
struct FitReport {
  int learner = -1;  ///< -1 server, k zone node
  std::vector<int> vehicles;
  std::vector<double> length_scales;
  int fits = 0;
  /// Real time: every sample this learner has learned so far (its fits since the start, a
  /// journal rebuild included), so a restarted server counts what it missed while down.
  std::int64_t total = 0;
  /// A zone node: every zone sample it refused so far (check_sample, the speed screen; journaled,
  /// so a restart keeps the count): the server counts them as delivered, and rejected.
  std::int64_t refused = 0;
};

/// The server's decision at the phase switch (sent once).
struct ZonePlan {
  ActionZones zones;
  std::vector<int> assignment;  ///< zone of each vehicle
  Vec2 global_max_uncertainty;
};

/// A zone plan as received: checks it against the map and the fleet (centres are water
/// indices, one peak and priority per zone, one zone or -1 per vehicle) and, when it came
/// without its cells (the wire carries centres, radius and priorities only), computes them
/// with fill_zone_cells. Returns the problem ("" = the plan is complete and valid).
std::string complete_zone_plan(const LakeMap& map, int vehicles, ZonePlan& plan);

}  // namespace aquafel
