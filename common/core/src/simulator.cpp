#include "aquafel/core/simulator.hpp"

#include <algorithm>
#include <memory>

namespace aquafel {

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
  vc.lawnmower_step = config.lawnmower_step;
  vc.lawnmower_axis = vehicle % 2;
  vc.lawnmower_first_sample_shifted = config.lawnmower_first_sample_shifted;
  vc.stream = {config.fleet_stream, config.vehicles};
  return vc;
}

std::uint64_t vehicle_seed(const MissionConfig& config, int vehicle) {
  if (config.fleet_stream) return config.seed;  // every vehicle replays the one fleet stream
  std::uint64_t z = config.seed * 0x9e3779b97f4a7c15ULL + std::uint64_t(vehicle + 1) * 0xbf58476d1ce4e5b9ULL;
  z ^= z >> 31;
  return z;
}

RunResult simulate(const LakeMap& map, const GroundTruth& truth, const MissionConfig& config) {
  RunResult r;
  const int v = config.vehicles;
  WaterKeeper keeper(map, config.projection);
  TruthSensor sensor(truth);
  const auto starts = mission_starts(config, keeper);
  std::vector<VehicleAgent> fleet;
  fleet.reserve(v);
  for (int i = 0; i < v; ++i)
    fleet.emplace_back(i, starts[i], keeper, vehicle_config(config, i), vehicle_seed(config, i), sensor);
  MissionServer server(map, config);
  std::vector<std::unique_ptr<ZoneNode>> nodes;
  std::vector<VehicleState> states(v);
  for (int i = 0; i < v; ++i) states[i] = fleet[i].state();
  const std::vector<double> truth_water = truth.on_water(map);
  std::size_t next_checkpoint = 0;
  std::vector<double> checkpoints = config.checkpoints;
  std::sort(checkpoints.begin(), checkpoints.end());

  auto zone_models = [&]() {
    std::vector<ZoneModel> models;
    for (auto& n : nodes) models.push_back(n->model(config.zone_models_whole_lake));
    return models;
  };
  auto record_checkpoints = [&]() {
    double mx = 0.0;
    for (const auto& s : states) mx = std::max(mx, s.distance);
    while (next_checkpoint < checkpoints.size() && mx >= checkpoints[next_checkpoint]) {
      const auto mean = server.current_mean(zone_models());
      r.checkpoints.push_back({checkpoints[next_checkpoint], mean_squared_error(truth_water, mean)});
      ++next_checkpoint;
    }
  };

  Step step = server.start(states);
  while (step != Step::kFinish) {
    switch (step) {
      case Step::kSample: {
        // Zone nodes in zone order, each zone's vehicles in vehicle order (as the authors' code).
        std::vector<int> order = server.sampling_vehicles();
        std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
          return server.learner_of(a) < server.learner_of(b);
        });
        for (int i : order) {
          const Sample s = fleet[i].take_sample(server.tick());
          states[i] = fleet[i].state();
          ++r.samples;
          const int learner = server.learner_of(i);
          if (learner < 0) {
            server.on_sample(s);
          } else {
            nodes[learner]->on_sample(s);
          }
        }
        for (auto& n : nodes) server.on_fit_report(n->end_sampling_event());
        step = server.after_sampling();
        break;
      }
      case Step::kMove: {
        for (int i = 0; i < v; ++i) {
          const Guidance* g = server.guidance_for(i);
          if (!g) g = &nodes[server.zone_plan().assignment[i]]->guidance();
          states[i] = fleet[i].step(*g, server.tick() + 1);
        }
        for (auto& n : nodes) n->on_states(states);
        ++r.iterations;
        step = server.after_move(states);
        record_checkpoints();
        break;
      }
      case Step::kSwitch: {
        r.exploration_mean = server.central().mean_on_lake();
        r.switch_samples = server.num_switch_samples();
        for (const auto& st : states) r.switch_distances.push_back(st.distance);
        for (auto& f : fleet) {
          f.on_zone_plan(server.zone_plan(), config.zone_memory);
          states[f.id()] = f.state();
        }
        server.on_vehicle_states(states);
        if (config.federated()) {
          const ZonePlan& plan = server.zone_plan();
          for (int k = 0; k < plan.zones.size(); ++k) {
            nodes.push_back(std::make_unique<ZoneNode>(map, config, k));
            for (const Sample& s : server.central_samples()) nodes.back()->on_exploration_sample(s);
            nodes.back()->on_plan(plan);
            nodes.back()->on_states(states);
          }
        }
        step = Step::kMove;
        break;
      }
      case Step::kFinish:
        break;
    }
  }
  for (auto& m : zone_models()) server.on_zone_model(m);
  server.final_map(r.mean, r.stddev);
  r.plan = server.zone_plan();
  for (auto& f : fleet) {
    r.tracks.push_back(f.track());
    r.distances.push_back(f.state().distance);
  }
  r.fits = server.central().num_fits();
  for (auto& n : nodes) r.fits += n->num_fits();
  r.rejected_samples = server.rejected_samples();
  return r;
}

RunMetrics score(const LakeMap& map, const GroundTruth& truth, const MissionConfig& config,
                 const RunResult& run) {
  const auto tw = truth.on_water(map);
  const ActionZones gt = compute_action_zones(map, tw, config.vehicles,
                                              config.zones.radius(config.vehicles),
                                              config.zones.threshold_fraction);
  return evaluate_run(tw, run.mean, gt);
}

}  // namespace aquafel
