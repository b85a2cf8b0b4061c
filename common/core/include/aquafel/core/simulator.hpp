#pragma once
/// In-process lock-step simulation: the server, zone-node and vehicle roles wired directly
/// (the same objects the DDS executables wire over topics), with a simulated sensor.
#include <functional>
#include <vector>

#include "aquafel/core/metrics.hpp"
#include "aquafel/core/server.hpp"
#include "aquafel/core/truth.hpp"
#include "aquafel/core/vehicle_agent.hpp"
#include "aquafel/core/zone_node.hpp"

namespace aquafel {

/// Sensor that reads a ground truth (noise-free, value of the containing cell).
class TruthSensor : public Sensor {
 public:
  explicit TruthSensor(const GroundTruth& truth) : truth_(&truth) {}
  double read(Vec2 p) override { return truth_->sample(p); }

 private:
  const GroundTruth* truth_;
};

struct Checkpoint {
  double distance = 0.0;  ///< cells (leading vehicle)
  double mse_lake = 0.0;
};

struct RunResult {
  Status status;
  std::vector<double> mean, stddev;       ///< final map on the water cells
  std::vector<double> exploration_mean;   ///< central model at the phase switch (AquaFeL)
  std::vector<std::vector<Vec2>> tracks;  ///< per vehicle
  std::vector<double> distances;          ///< per vehicle, cells
  ZonePlan plan;                          ///< AquaFeL only
  std::vector<Checkpoint> checkpoints;
  int samples = 0;           ///< samples taken by the fleet
  int fits = 0;              ///< GP fits (server + nodes)
  int iterations = 0;
  int switch_samples = 0;    ///< central data set size at the phase switch
  std::vector<double> switch_distances;  ///< per vehicle at the phase switch, cells
  int rejected_samples = 0;
};

/// Derived vehicle start positions (default table, projected into the safe area).
std::vector<Vec2> mission_starts(const MissionConfig& config, const WaterKeeper& keeper);
VehicleConfig vehicle_config(const MissionConfig& config, int vehicle);
/// Seed of a vehicle's random stream.
std::uint64_t vehicle_seed(const MissionConfig& config, int vehicle);

/// Runs one mission to the end. Deterministic for a given config (seed included).
RunResult simulate(const LakeMap& map, const GroundTruth& truth, const MissionConfig& config);

/// Metrics of a run against the truth (ground-truth zones with the mission's radius).
RunMetrics score(const LakeMap& map, const GroundTruth& truth, const MissionConfig& config,
                 const RunResult& run);

}  // namespace aquafel
