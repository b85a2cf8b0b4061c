#pragma once
/// In-process lock-step simulation: the server, zone-node and vehicle roles wired directly
/// (the same objects the DDS executables wire over topics), with a simulated sensor.
#include <functional>
#include <vector>

#include "aquafel/core/metrics.hpp"
#include "aquafel/core/run_result.hpp"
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
  double read_at(Vec2 p, double clock) override { return truth_->sample_at(p, clock); }

 private:
  const GroundTruth* truth_;
};

/// Sensor of several water parameters: truths[k] is parameter k's ground truth.
class TruthsSensor : public Sensor {
 public:
  explicit TruthsSensor(std::vector<const GroundTruth*> truths) : truths_(std::move(truths)) {}
  double read(Vec2 p) override { return truths_.at(0)->sample(p); }
  double read_at(Vec2 p, double clock) override { return truths_.at(0)->sample_at(p, clock); }
  std::vector<double> read_all(Vec2 p, double clock) override {
    std::vector<double> v;
    for (const GroundTruth* t : truths_) v.push_back(t->sample_at(p, clock));
    return v;
  }

 private:
  std::vector<const GroundTruth*> truths_;
};

/// Pointers to each of `truths` (for TruthsSensor and simulate).
std::vector<const GroundTruth*> truth_pointers(const std::vector<GroundTruth>& truths);

/// Derived vehicle start positions (default table, projected into the safe area).
std::vector<Vec2> mission_starts(const MissionConfig& config, const WaterKeeper& keeper);
VehicleConfig vehicle_config(const MissionConfig& config, int vehicle);
/// Seed of a vehicle's random stream.
std::uint64_t vehicle_seed(const MissionConfig& config, int vehicle);

class InMemoryBus;
class ServerRole;
class VehicleRole;
struct ProtocolConfig;
struct ServerRoleConfig;
struct NodeRoleConfig;
struct VehicleRoleConfig;
/// Observers the caller may attach to role instances as the bus creates them (each restart
/// creates a new instance).
struct MissionRoleHooks {
  std::function<void(ServerRole&)> server;
  std::function<void(VehicleRole&)> vehicle;
  /// Before each role is made (each boot): e.g. real time instead of lock-step, or other boot ids.
  std::function<void(ServerRoleConfig&)> server_config;
  std::function<void(int zone, NodeRoleConfig&)> node_config;
  std::function<void(int vehicle, VehicleRoleConfig&)> vehicle_config;
};
/// Adds the server, the zone nodes (federated: one per possible zone) and the vehicles of a
/// mission to an in-memory bus. `map`, `keeper` and `sensor` must outlive the bus.
void add_mission_roles(InMemoryBus& bus, const LakeMap& map, const MissionConfig& config,
                       const WaterKeeper& keeper, Sensor& sensor, const ProtocolConfig& protocol,
                       const MissionRoleHooks& hooks = {});

/// Runs one mission to the end over the in-memory bus (no faults). Deterministic for a given config (seed included).
RunResult simulate(const LakeMap& map, const GroundTruth& truth, const MissionConfig& config);
/// Several water parameters (config.gp.parameters): truths[k] is parameter k's field; the
/// checkpoints score the first parameter.
RunResult simulate(const LakeMap& map, const std::vector<const GroundTruth*>& truths, const MissionConfig& config);

/// The mission clock at the end of a run (its last sample's, or the lead vehicle's distance).
double end_clock(const RunResult& run);

/// Metrics of a run against the truth at the run's end (ground-truth zones with the mission's
/// radius; a drifting truth where it has moved by then).
RunMetrics score(const LakeMap& map, const GroundTruth& truth, const MissionConfig& config,
                 const RunResult& run);
/// Parameter k's metrics: its map against its truth (ground-truth zones of that field).
RunMetrics score_parameter(const LakeMap& map, const GroundTruth& truth, const MissionConfig& config,
                           const RunResult& run, int k);

}  // namespace aquafel
