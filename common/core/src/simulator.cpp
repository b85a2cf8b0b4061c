#include "aquafel/core/simulator.hpp"

#include <algorithm>
#include <memory>
#include <stdexcept>

#include "aquafel/core/bus.hpp"
#include "aquafel/core/node_role.hpp"
#include "aquafel/core/server_role.hpp"
#include "aquafel/core/vehicle_role.hpp"

namespace aquafel {

std::vector<const GroundTruth*> truth_pointers(const std::vector<GroundTruth>& truths) {
  std::vector<const GroundTruth*> out;
  for (const GroundTruth& t : truths) out.push_back(&t);
  return out;
}

std::vector<Vec2> mission_starts(const MissionConfig& config, const WaterKeeper& keeper) {
  std::vector<Vec2> s = config.starts.empty() ? default_starts(config.vehicles) : config.starts;
  for (Vec2& p : s)
    if (!keeper.is_safe(p)) p = keeper.project(p).position;
  return s;
}

VehicleConfig vehicle_config(const MissionConfig& config, int vehicle) {
  VehicleConfig vc;
  vc.motion = config.planner == Planner::kLawnmower ? Motion::kLawnmower : Motion::kSwarm;
  vc.vmax = config.vmax;
  vc.budget = config.total_distance;
  vc.clip_to_budget = config.clip_to_budget;
  vc.keep_off_land = config.keep_off_land;
  vc.route_round_islands = config.route_round_islands;
  vc.lawnmower_step = config.lawnmower_step;
  vc.lawnmower_axis = vehicle % 2;
  vc.lawnmower_first_sample_shifted = config.lawnmower_first_sample_shifted;
  vc.stream = {config.fleet_stream, config.vehicles};
  vc.parameters = config.gp.parameters;
  vc.index_rule = config.gp.index_rule;
  return vc;
}

std::uint64_t vehicle_seed(const MissionConfig& config, int vehicle) {
  if (config.fleet_stream) return config.seed;  // every vehicle replays the one fleet stream
  std::uint64_t z = config.seed * 0x9e3779b97f4a7c15ULL + std::uint64_t(vehicle + 1) * 0xbf58476d1ce4e5b9ULL;
  z ^= z >> 31;
  return z;
}

std::vector<std::unique_ptr<VehicleAgent>> make_fleet(const MissionConfig& config, const WaterKeeper& keeper,
                                                      Sensor& sensor) {
  const auto starts = mission_starts(config, keeper);
  std::vector<std::unique_ptr<VehicleAgent>> fleet;
  for (int i = 0; i < config.vehicles; ++i)
    fleet.push_back(std::make_unique<VehicleAgent>(i, starts[i], keeper, vehicle_config(config, i),
                                                   vehicle_seed(config, i), sensor));
  return fleet;
}

void add_mission_roles(InMemoryBus& bus, const LakeMap& map, const MissionConfig& config,
                       const WaterKeeper& keeper, Sensor& sensor, const ProtocolConfig& protocol,
                       const MissionRoleHooks& hooks) {
  ServerRoleConfig sc;
  sc.protocol = protocol;
  bus.add({RoleKind::kServer, 0}, [&map, config, sc, hooks](std::uint32_t boot, Journal& j) {
    ServerRoleConfig c = sc;
    c.boot = boot;
    if (hooks.server_config) hooks.server_config(c);
    auto r = std::make_unique<ServerRole>(map, config, c, &j);
    if (hooks.server) hooks.server(*r);
    return r;
  });
  if (config.federated())
    for (int k = 0; k < config.vehicles; ++k) {
      bus.add({RoleKind::kNode, k}, [&map, config, protocol, k, hooks](std::uint32_t boot, Journal& j) {
        NodeRoleConfig c;
        c.protocol = protocol;
        c.boot = boot;
        if (hooks.node_config) hooks.node_config(k, c);
        return std::make_unique<NodeRole>(map, config, k, c, &j);
      });
    }
  const auto starts = mission_starts(config, keeper);
  for (int i = 0; i < config.vehicles; ++i) {
    bus.add({RoleKind::kVehicle, i}, [&keeper, &sensor, config, protocol, starts, i, hooks](std::uint32_t boot,
                                                                                              Journal& j) {
      VehicleRoleConfig c;
      c.protocol = protocol;
      c.boot = boot;
      c.zone_memory = config.zone_memory;
      c.lambda = config.lambda;
      if (hooks.vehicle_config) hooks.vehicle_config(i, c);
      auto agent = std::make_unique<VehicleAgent>(i, starts[i], keeper, vehicle_config(config, i),
                                                  vehicle_seed(config, i), sensor);
      auto r = std::make_unique<VehicleRole>(i, std::move(agent), config.vehicles, config.federated(), c, nullptr, &j);
      if (hooks.vehicle) hooks.vehicle(*r);
      return r;
    });
  }
}

const std::vector<double>& parameter_mean(const RunResult& r, int k) {
  if (k == 0) return r.mean;
  if (k < 0 || static_cast<std::size_t>(k) > r.extra_mean.size())
    throw std::out_of_range("the run has no map of parameter " + std::to_string(k));
  return r.extra_mean[static_cast<std::size_t>(k - 1)];
}

const std::vector<double>& parameter_stddev(const RunResult& r, int k) {
  if (k == 0) return r.stddev;
  if (k < 0 || static_cast<std::size_t>(k) > r.extra_stddev.size())
    throw std::out_of_range("the run has no map of parameter " + std::to_string(k));
  return r.extra_stddev[static_cast<std::size_t>(k - 1)];
}

double end_clock(const RunResult& run) {
  double clock = 0.0;
  for (const Sample& s : run.taken) clock = std::max(clock, s.clock);
  for (double d : run.distances) clock = std::max(clock, d);
  return clock;
}

RunResult simulate(const LakeMap& map, const GroundTruth& truth, const MissionConfig& config) {
  return simulate(map, std::vector<const GroundTruth*>{&truth}, config);
}

RunResult simulate(const LakeMap& map, const std::vector<const GroundTruth*>& truths, const MissionConfig& config) {
  if (static_cast<int>(truths.size()) != config.gp.num_parameters())
    throw std::invalid_argument("simulate: " + std::to_string(truths.size()) + " ground truths for " +
                                std::to_string(config.gp.num_parameters()) + " water parameters");
  const GroundTruth& truth = *truths[0];
  WaterKeeper keeper(map, config.projection);
  TruthsSensor sensor(truths);
  InMemoryBus bus(config.seed);
  const std::vector<double> truth_water = truth.on_water(map);
  std::vector<double> checkpoints = config.checkpoints;
  std::sort(checkpoints.begin(), checkpoints.end());
  std::size_t next_checkpoint = 0;
  std::vector<Checkpoint> recorded;
  ServerRole* server = nullptr;
  MissionRoleHooks hooks;
  hooks.server = [&](ServerRole& s) {
    server = &s;
    if (checkpoints.empty()) return;
    s.on_iteration = [&](const std::vector<VehicleState>& states) {
      double mx = 0.0;
      for (const auto& st : states) mx = std::max(mx, st.distance);
      while (next_checkpoint < checkpoints.size() && mx >= checkpoints[next_checkpoint]) {
        std::vector<ZoneModel> models;
        if (config.federated())
          for (int k = 0; k < config.vehicles; ++k) {
            auto* n = dynamic_cast<NodeRole*>(bus.role({RoleKind::kNode, k}));
            if (n && n->active()) models.push_back(n->model());
          }
        const std::vector<double> now_water = truth.drifting() ? truth.at_clock(mx).on_water(map) : truth_water;
        recorded.push_back({checkpoints[next_checkpoint], mean_squared_error(now_water, server->current_mean(models))});
        ++next_checkpoint;
      }
    };
  };
  std::vector<Sample> taken;
  hooks.vehicle = [&taken](VehicleRole& v) {
    v.on_sample_taken = [&taken](const Sample& s, double, bool) { taken.push_back(s); };
  };
  add_mission_roles(bus, map, config, keeper, sensor, ProtocolConfig{}, hooks);
  bus.run(kNever);
  RunResult r = server->result();
  r.taken = std::move(taken);
  if (!server->failure().empty()) r.status = Status::Precondition(server->failure());
  r.checkpoints = recorded;
  r.tracks.clear();
  r.distances.clear();
  for (int i = 0; i < config.vehicles; ++i) {
    const auto* v = dynamic_cast<VehicleRole*>(bus.role({RoleKind::kVehicle, i}));
    r.tracks.push_back(v->agent().track());
    r.distances.push_back(v->agent().state().distance);
    r.delivery.taken += v->taken();
  }
  return r;
}

RunMetrics score(const LakeMap& map, const GroundTruth& truth, const MissionConfig& config,
                 const RunResult& run) {
  return score_parameter(map, truth, config, run, 0);
}

RunMetrics score_parameter(const LakeMap& map, const GroundTruth& truth, const MissionConfig& config,
                           const RunResult& run, int k) {
  const auto tw = truth.at_clock(end_clock(run)).on_water(map);
  const ActionZones gt = compute_action_zones(map, tw, config.vehicles,
                                              config.zones.radius(config.vehicles),
                                              config.zones.threshold_fraction);
  RunMetrics m = evaluate_run(tw, parameter_mean(run, k), gt);
  for (const Vec2& v : run.zone_drifts) m.drift_error.push_back((v - truth.drift()).norm());
  if (!run.zone_drifts.empty()) m.drift_error_lake = (run.drift - truth.drift()).norm();
  return m;
}

}  // namespace aquafel
