#include "aquafel/core/mission.hpp"

#include <cmath>

namespace aquafel {

const std::vector<Planner>& all_planners() {
  static const std::vector<Planner> all{Planner::kLawnmower,        Planner::kClassicPso,
                                        Planner::kEgpsoExplore,     Planner::kEgpsoExploit,
                                        Planner::kEpsilonGreedy,    Planner::kAquafelFederated,
                                        Planner::kAquafelCentralized};
  return all;
}

const char* to_string(Planner p) {
  switch (p) {
    case Planner::kLawnmower: return "lawnmower";
    case Planner::kClassicPso: return "classic_pso";
    case Planner::kEgpsoExplore: return "egpso_explore";
    case Planner::kEgpsoExploit: return "egpso_exploit";
    case Planner::kEpsilonGreedy: return "epsilon_greedy";
    case Planner::kAquafelFederated: return "aquafel_federated";
    case Planner::kAquafelCentralized: return "aquafel_centralized";
  }
  return "?";
}

bool parse_planner(const std::string& s, Planner* out) {
  for (Planner p : all_planners())
    if (s == to_string(p)) {
      *out = p;
      return true;
    }
  return false;
}

const char* to_string(Profile p) {
  switch (p) {
    case Profile::kReference: return "reference";
    case Profile::kPaper: return "paper";
    case Profile::kImproved: return "improved";
  }
  return "?";
}

bool parse_profile(const std::string& s, Profile* out) {
  for (Profile p : {Profile::kReference, Profile::kPaper, Profile::kImproved})
    if (s == to_string(p)) {
      *out = p;
      return true;
    }
  return false;
}

std::vector<std::string> MissionConfig::validate() const {
  std::vector<std::string> p;
  if (vehicles < 1) p.push_back("vehicles must be >= 1");
  if (!starts.empty() && static_cast<int>(starts.size()) != vehicles)
    p.push_back("starts has " + std::to_string(starts.size()) + " positions for " +
                std::to_string(vehicles) + " vehicles");
  for (const auto& s : starts)
    if (!std::isfinite(s.x) || !std::isfinite(s.y)) p.push_back("a start position is not finite");
  // A second line of defence behind the loaders: a larger budget (or inf, NaN) never ends.
  if (!(total_distance > 0 && total_distance <= 1e6))
    p.push_back("total_distance must be in (0, 1e6] cells");
  if (two_phase() && !(exploration_distance > 0 && exploration_distance < total_distance))
    p.push_back("exploration_distance must be in (0, total_distance)");
  if (!(lambda > 0 && std::isfinite(lambda))) p.push_back("lambda must be finite and > 0");
  if (!(vmax > 0 && std::isfinite(vmax))) p.push_back("vmax must be finite and > 0");
  if (!(check_interval >= 0)) p.push_back("check_interval must be >= 0");
  if (!(lawnmower_step > 0)) p.push_back("lawnmower_step must be > 0");
  if (max_iterations < 1) p.push_back("max_iterations must be >= 1");
  if (sensor_range_set && !(std::isfinite(sensor_range_lo) && std::isfinite(sensor_range_hi) &&
                            sensor_range_lo < sensor_range_hi))
    p.push_back("sensor range must be finite with lo < hi");
  for (auto& s : zones.validate()) p.push_back(s);
  for (auto& s : gp.validate()) p.push_back(s);
  return p;
}

std::vector<Vec2> default_starts(int vehicles) {
  static const Vec2 table[] = {{8, 56}, {37, 16}, {78, 81}, {74, 124}, {20, 40},
                               {32, 92}, {64, 60}, {52, 10}, {91, 113}, {49, 51}};
  std::vector<Vec2> out;
  for (int i = 0; i < vehicles; ++i) {
    Vec2 p = table[i % 10];
    p.x += 3.0 * (i / 10);
    out.push_back(p);
  }
  return out;
}

MissionConfig make_mission(Planner planner, Profile profile, int vehicles,
                           double lake_length_cells) {
  MissionConfig m;
  m.planner = planner;
  m.profile = profile;
  m.vehicles = vehicles;
  m.zones.length_cells = lake_length_cells;
  if (planner != Planner::kAquafelFederated && planner != Planner::kAquafelCentralized)
    m.exploration_distance = m.total_distance;
  switch (profile) {
    case Profile::kReference:
      break;  // the defaults above are the authors' code
    case Profile::kPaper:
      m.lambda = 0.3;
      m.exploit.c4 = 3.6703;
      m.epsilon = {65.0, 135.0, 0.13, 0.95, 0.05};
      m.zone_best = ZoneBestRule::kBestPersonalBest;
      m.fleet_stream = false;
      break;
    case Profile::kImproved:
      m.fleet_stream = false;
      m.lambda = 0.3;
      m.zone_best = ZoneBestRule::kBestPersonalBest;
      m.fusion = FusionMode::kBcm;
      m.zone_models_whole_lake = true;
      m.stuck_leader_stop = false;
      m.targets_in_safe_area = true;
      m.spread_uncertainty_targets = true;
      m.lawnmower_first_sample_shifted = false;
      m.check_interval = 0.0;
      m.clip_to_budget = true;
      m.route_round_islands = true;
      m.zone_map_after_peak = true;
      m.seek_memory_weight = 0.25;
      m.spare_vehicles_explore = true;
      m.spare_target_travel_cost = 0.5;
      m.spare_target_commit = 0.5;
      m.epsilon = {65.0, 135.0, 0.13, 0.95, 0.05};
      break;
  }
  return m;
}

}  // namespace aquafel
