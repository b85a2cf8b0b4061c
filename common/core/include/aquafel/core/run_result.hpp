#pragma once
/// What a mission produced: the final map, tracks, counters, and the faults the server saw.
#include <string>
#include <vector>

#include "aquafel/core/admission.hpp"
#include "aquafel/core/messages.hpp"
#include "aquafel/core/role.hpp"
#include "aquafel/core/types.hpp"

namespace aquafel {

/// Samples on their way to the learners, as the server and the zone nodes counted them.
/// `taken` comes from the vehicles' own stores; lost = taken - accepted - rejected.
struct Delivery {
  long taken = 0;
  long accepted = 0;
  long rejected = 0;
  long duplicates = 0;
};

struct Checkpoint {
  double distance = 0.0;  ///< cells (leading vehicle)
  double mse_lake = 0.0;
};

/// The central learner's model (and the zone learners the server role hosts): its size and the
/// wall time of its refreshes (Learner::refresh_seconds).
struct ModelStats {
  std::string backend;  ///< dense | gmrf
  int cells = 0;        ///< water cells
  int nodes = 0;        ///< GMRF lattice nodes (0: dense)
  int samples = 0;      ///< distinct sampled cells of the central learner
  int refreshes = 0;
  double refresh_s_median = 0.0;
  double refresh_s_max = 0.0;
};

/// One zone node's estimate of the lake's current (ZoneModel::current): cells per unit of
/// mission clock, and its log-likelihood gain over no drift.
struct CurrentEvidence {
  int zone = -1;
  Vec2 current;
  double gain = 0.0;
  std::vector<float> profile;  ///< its gains on the drift search grid (estimate_drift)
};

struct RunResult {
  Status status;
  std::vector<double> mean, stddev;       ///< final map on the water cells (the first parameter's)
  /// Several water parameters: the final maps of parameters 1..K-1.
  std::vector<std::vector<double>> extra_mean, extra_stddev;
  std::vector<double> exploration_mean;   ///< central model at the phase switch (AquaFeL)
  std::vector<std::vector<Vec2>> tracks;  ///< per vehicle
  std::vector<Sample> taken;              ///< every sample the vehicles took (position, value), in order
  std::vector<double> distances;          ///< per vehicle, cells
  ZonePlan plan;                          ///< AquaFeL only
  std::vector<Checkpoint> checkpoints;
  int samples = 0;           ///< samples taken by the fleet
  int fits = 0;              ///< GP fits (server + nodes)
  int iterations = 0;
  int switch_samples = 0;    ///< central data set size at the phase switch
  std::vector<double> switch_distances;  ///< per vehicle at the phase switch, cells
  int rejected_samples = 0;
  /// The server's refusals by reason key at the end (lock-step; see Role::rejections()).
  Rejections rejections;
  Delivery delivery;
  std::vector<PeerEvent> events;  ///< lost / back / restarted peers, zone take-overs
  ModelStats model;
  /// Moving pollution (model.drift: estimate): the central learner's drift and each zone's
  /// (MissionServer::zone_drifts), cells per unit of mission clock; the clock the map describes.
  Vec2 drift;
  double drift_gain = 0.0;  ///< the central drift's log-likelihood gain (federated: the fused one)
  std::vector<Vec2> zone_drifts;
  /// Federated: each zone node's estimate of the lake's current and its gain, the evidence
  /// fuse_drift combined (MissionServer::current_evidence).
  std::vector<CurrentEvidence> current_evidence;
  double map_clock = 0.0;
};

/// Parameter k's final map of a run (k = 0: mean / stddev).
const std::vector<double>& parameter_mean(const RunResult& r, int k);
const std::vector<double>& parameter_stddev(const RunResult& r, int k);

}  // namespace aquafel
