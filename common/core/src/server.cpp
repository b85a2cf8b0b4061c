#include "aquafel/core/server.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "aquafel/core/random.hpp"

namespace aquafel {
namespace {
double mean_of(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
}
double max_of(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }
bool all_finished(const std::vector<VehicleState>& states) {
  return std::all_of(states.begin(), states.end(), [](const VehicleState& s) { return s.done; });
}
}  // namespace

MissionServer::MissionServer(const LakeMap& map, const MissionConfig& config)
    : map_(&map),
      config_(config),
      keeper_(map, config.projection),
      v_(config.vehicles),
      central_(std::make_unique<Learner>(map, config.gp)),
      dist_(config.vehicles, 0.0),
      ls_(config.vehicles, 1.0),
      last_sample_dist_(config.vehicles, 0.0),
      eps_rng_(config.seed ^ 0x9e3779b97f4a7c15ULL),
      screen_(plausibility_of(config)) {
  auto problems = config_.validate();
  if (!problems.empty()) throw std::invalid_argument("mission: " + join_problems(problems));
  target_cells_.resize(map.num_water());
  std::iota(target_cells_.begin(), target_cells_.end(), 0);
  if (config_.targets_in_safe_area) target_cells_ = keeper_.safe_subset(target_cells_);
  guidance_.resize(1);
  guidance_[0].swarm = -1;
  guidance_[0].inertia = config_.inertia;
  switch (config_.planner) {
    case Planner::kClassicPso: guidance_[0].coeff = config_.classic; break;
    case Planner::kEgpsoExploit: guidance_[0].coeff = config_.exploit; break;
    default: guidance_[0].coeff = config_.explore; break;
  }
}

int MissionServer::learner_of(int vehicle) const {
  if (phase_ == Phase::kExploitation && config_.federated() && vehicle >= 0 &&
      vehicle < static_cast<int>(plan_.assignment.size()))
    return plan_.assignment[vehicle];
  return -1;
}

const Guidance* MissionServer::guidance_for(int vehicle) const {
  if (phase_ != Phase::kExploitation) return &guidance_[0];
  const int zone = plan_.assignment.at(vehicle);
  if (config_.federated() && zone >= 0) return nullptr;
  return &guidance_.at(1 + zone);  // a spare vehicle (-1): the fleet's exploration guidance
}

bool MissionServer::has_spare_vehicles() const {
  if (phase_ != Phase::kExploitation) return false;
  for (int v = 0; v < v_; ++v)
    if (leads_fleet(v) && !lost_.count(v)) return true;
  return false;
}

Step MissionServer::start(const std::vector<VehicleState>& initial) {
  states_ = initial;
  for (const auto& s : initial) {
    fleet_best_.update(s);
    dist_.at(s.vehicle) = s.distance;
  }
  guidance_[0].gbest = fleet_best_.position;
  to_sample_.resize(v_);
  std::iota(to_sample_.begin(), to_sample_.end(), 0);
  prev_max_ = live_max();
  begin_check_interval();
  return Step::kSample;
}

std::pair<std::string, std::string> classify_sample(const LakeMap& map, int vehicles, const Sample& s,
                                                    int parameters) {
  if (s.vehicle < 0 || s.vehicle >= vehicles)
    return {reason::kUnknownVehicle, "sample from unknown vehicle " + std::to_string(s.vehicle) + " (fleet of " +
                                         std::to_string(vehicles) + ")"};
  if (static_cast<int>(s.extra.size()) != parameters - 1)
    return {reason::kWrongValues, "sample from vehicle " + std::to_string(s.vehicle) + " carries " +
                                  std::to_string(s.extra.size() + 1) + " values; the mission measures " +
                                  std::to_string(parameters) + " parameters"};
  bool finite = std::isfinite(s.value);
  for (double v : s.extra) finite = finite && std::isfinite(v);
  if (!finite || !std::isfinite(s.position.x) || !std::isfinite(s.position.y))
    return {reason::kNonFinite, "non-finite sample from vehicle " + std::to_string(s.vehicle)};
  if (!map.is_water(s.cell()))
    return {reason::kOffLake, "sample off the lake at (" + std::to_string(s.position.x) + ", " +
                                  std::to_string(s.position.y) + ") from vehicle " + std::to_string(s.vehicle)};
  return {"", ""};
}

std::string check_sample(const LakeMap& map, int vehicles, const Sample& s, int parameters) {
  return classify_sample(map, vehicles, s, parameters).second;
}

bool MissionServer::on_sample(const Sample& s) {
  auto verdict = classify_sample(*map_, v_, s, config_.gp.num_parameters());
  if (verdict.first.empty()) verdict = screen_.check(s);
  if (!verdict.first.empty()) {
    ++rejected_;
    ++rejections_[verdict.first];
    last_rejection_ = verdict.second;
    return false;
  }
  screen_.accept(s);
  if (phase_ == Phase::kExploration) central_samples_.push_back(s);
  const int zone = phase_ == Phase::kExploitation && s.vehicle < static_cast<int>(plan_.assignment.size())
                       ? plan_.assignment[s.vehicle]
                       : -1;
  if (zone >= 0 && zone < static_cast<int>(zone_positions_.size())) zone_positions_[zone].push_back(s.position);
  ls_[s.vehicle] = central_->add_and_fit(s);
  return true;
}

void MissionServer::on_fit_report(const FitReport& r) {
  for (std::size_t i = 0; i < r.vehicles.size(); ++i)
    if (r.vehicles[i] >= 0 && r.vehicles[i] < v_) ls_[r.vehicles[i]] = r.length_scales[i];
}

std::vector<Vec2> MissionServer::spread_targets(const std::vector<double>& sd) {
  // Highest-std eligible cells, pairwise >= separation apart (greedy), then matched to vehicles
  // by repeatedly taking the closest (vehicle, target) pair. Before every vehicle's position is
  // known (real time: a sample may come before the first states) there is nothing to match:
  // empty targets send every vehicle to the maximum uncertainty.
  if (states_.size() != static_cast<std::size_t>(v_) || target_cells_.empty()) return {};
  // The vehicles the fleet swarm holds (after the switch: the spare ones) share the targets.
  std::vector<int> led;
  for (int v = 0; v < v_; ++v)
    if (leads_fleet(v)) led.push_back(v);
  const int n = static_cast<int>(led.size());
  if (n == 0) return {};
  // After the switch the led vehicles are the spares (MissionConfig::spare_target_*).
  if (phase_ == Phase::kExploitation &&
      (config_.spare_target_travel_cost > 0.0 || config_.spare_target_commit > 0.0)) {
    std::vector<Vec2> positions(v_);
    for (int v = 0; v < v_; ++v) positions[v] = states_[v].position;
    return spare_targets_.update(*map_, target_cells_, sd, positions, led, config_);
  }
  const std::vector<int> order = cells_by_std(target_cells_, sd);
  std::vector<Vec2> picks;
  const double sep2 = config_.target_separation * config_.target_separation;
  for (int i : order) {
    const Vec2 p = map_->water_position(i);
    bool far = true;
    for (const Vec2& q : picks) far &= (p.x - q.x) * (p.x - q.x) + (p.y - q.y) * (p.y - q.y) >= sep2;
    if (far) picks.push_back(p);
    if (static_cast<int>(picks.size()) == n) break;
  }
  while (static_cast<int>(picks.size()) < n) picks.push_back(picks.front());
  std::vector<Vec2> out(v_, picks.front());
  std::vector<bool> vused(n, false), tused(n, false);
  for (int round = 0; round < n; ++round) {
    int bv = -1, bt = -1;
    double best = 1e300;
    for (int v = 0; v < n; ++v)
      for (int t = 0; t < n; ++t) {
        if (vused[v] || tused[t]) continue;
        const double d = distance(states_[led[v]].position, picks[t]);
        if (d < best) best = d, bv = v, bt = t;
      }
    vused[bv] = tused[bt] = true;
    out[led[bv]] = picks[bt];
  }
  return out;
}

void MissionServer::update_central_guidance() {
  if (phase_ != Phase::kExploitation || has_spare_vehicles()) {
    int mm = -1, mu = -1;
    if (!config_.targets_in_safe_area && !config_.spread_uncertainty_targets) {
      const Learner::Maxima m = central_->update_maxima();
      mm = m.max_mean;
      mu = m.max_uncertainty;
    } else {
      std::vector<double> mean, sd;
      central_->predict_lake(mean, sd);
      for (int i : target_cells_) {
        if (mm < 0 || mean[i] > mean[mm]) mm = i;
        if (mu < 0 || sd[i] > sd[mu]) mu = i;
      }
      if (config_.spread_uncertainty_targets) guidance_[0].uncertainty_targets = spread_targets(sd);
    }
    max_mean_ = map_->water_position(mm);
    max_uncertainty_ = map_->water_position(mu);
    guidance_[0].max_mean = max_mean_;
    guidance_[0].max_uncertainty = max_uncertainty_;
    ++guidance_[0].version;
  }
  if (phase_ == Phase::kExploitation && !config_.federated()) {
    const auto maxima = central_->maxima_per_region(zone_targets_);
    for (int k = 0; k < plan_.zones.size(); ++k) {
      guidance_[1 + k].max_mean = map_->water_position(maxima[k].max_mean);
      guidance_[1 + k].max_uncertainty = map_->water_position(maxima[k].max_uncertainty);
      guidance_[1 + k].coeff = zone_coefficients(config_, zone_positions_[k], guidance_[1 + k].max_mean);
      ++guidance_[1 + k].version;
    }
  }
}

Step MissionServer::after_sampling() {
  for (int v : to_sample_) last_sample_dist_[v] = dist_[v];
  to_sample_.clear();
  if (phase_ != Phase::kExploitation || !config_.federated() || has_spare_vehicles()) update_central_guidance();
  if (tick_ == 0) return Step::kMove;  // the initial samples
  return checks_after_iteration();
}

double MissionServer::live_max() const {
  bool any = false;
  double mx = 0.0;
  for (std::size_t v = 0; v < dist_.size(); ++v)
    if (!lost_.count(static_cast<int>(v))) mx = any ? std::max(mx, dist_[v]) : dist_[v], any = true;
  return any ? mx : max_of(dist_);
}

double MissionServer::live_mean() const {
  double sum = 0.0;
  int n = 0;
  for (std::size_t v = 0; v < dist_.size(); ++v)
    if (!lost_.count(static_cast<int>(v))) sum += dist_[v], ++n;
  return n == 0 ? mean_of(dist_) : sum / n;
}

double MissionServer::min_length_scale() const { return *std::min_element(ls_.begin(), ls_.end()); }

void MissionServer::schedule_sampling() {
  to_sample_.clear();
  if (config_.sampling == SamplingRule::kFleetMean) {
    if (mean_of(dist_) - last_sample_mean_ >= config_.lambda * min_length_scale()) {
      last_sample_mean_ = mean_of(dist_);
      to_sample_.resize(v_);
      std::iota(to_sample_.begin(), to_sample_.end(), 0);
    }
  } else {
    for (int v = 0; v < v_; ++v)
      if (dist_[v] - last_sample_dist_[v] >= config_.lambda * ls_[v]) to_sample_.push_back(v);
  }
}

Step MissionServer::after_move(const std::vector<VehicleState>& states) {
  ++tick_;
  states_ = states;
  for (const auto& s : states) dist_.at(s.vehicle) = s.distance;
  for (const auto& s : states)
    if (leads_fleet(s.vehicle)) fleet_best_.update(s);
  guidance_[0].gbest = fleet_best_.position;
  update_zone_bests();
  schedule_sampling();
  if (!to_sample_.empty()) return Step::kSample;
  return checks_after_iteration();
}

void MissionServer::update_zone_bests() {
  if (phase_ != Phase::kExploitation || config_.federated()) return;
  for (int k = 0; k < plan_.zones.size(); ++k) {
    std::vector<int> members;
    for (int v = 0; v < v_; ++v)
      if (plan_.assignment[v] == k) members.push_back(v);
    Vec2 best;
    if (zone_best(states_, members, config_.zone_best, &best)) guidance_[1 + k].gbest = best;
  }
}

void MissionServer::on_vehicle_states(const std::vector<VehicleState>& states) {
  states_ = states;
  update_zone_bests();
}

void MissionServer::begin_check_interval() {
  interval_start_mean_ = live_mean();
  interval_start_max_ = live_max();
  if (config_.planner == Planner::kEpsilonGreedy) {
    const auto& e = config_.epsilon;
    const double d = max_of(dist_);
    if (d <= e.d0) eps_ = e.start;
    else if (d >= e.df) eps_ = e.end;
    else eps_ -= e.delta;
    const double val = unit_from_u64(eps_rng_());
    guidance_[0].coeff = eps_ >= val ? config_.explore : config_.exploit;
    ++guidance_[0].version;
  }
}

Step MissionServer::checks_after_iteration() {
  const double mx = live_max();
  const bool leader_stuck = mx == prev_max_;
  prev_max_ = mx;
  bool interval_over = live_mean() - interval_start_mean_ >= config_.check_interval;
  if (config_.stuck_leader_stop && leader_stuck) interval_over = true;
  if (!interval_over && !all_finished(states_)) return Step::kMove;
  return end_check_interval();
}

Step MissionServer::end_check_interval() {
  const double mx = max_of(dist_);  // the phase ends at the leading vehicle's distance
  const bool stalled = config_.stuck_leader_stop && live_max() == interval_start_max_;
  const bool all_done = all_finished(states_);
  const double phase_end = (phase_ == Phase::kExploration && config_.two_phase())
                               ? config_.exploration_distance
                               : config_.total_distance;
  const bool reached = mx >= phase_end;
  if (phase_ == Phase::kExploration && config_.two_phase() && (reached || stalled)) {
    switch_phase();
    begin_check_interval();
    return Step::kSwitch;
  }
  if (reached || stalled || all_done || tick_ > config_.max_iterations) {
    phase_ = Phase::kDone;
    return Step::kFinish;
  }
  begin_check_interval();
  return Step::kMove;
}

void MissionServer::switch_phase() {
  switch_samples_ = central_->num_samples();
  if (config_.federated() && relative_encoding(config_.model_coding.encoding)) {
    // q8-delta's reference (resolved()) now, while the zone nodes compute theirs.
    exploration_model(*map_, config_.gp, central_samples_, reference_mean_, reference_sd_);
    reference_of_ = central_samples_.size();
    has_reference_ = true;
  }
  std::vector<double> mean(map_->num_water()), sd;
  central_->predict_lake(mean, sd);
  plan_.zones = compute_action_zones(*map_, mean, v_, config_.zones.radius(v_),
                                     config_.zones.threshold_fraction);
  std::vector<Vec2> pos;
  for (const auto& s : states_) pos.push_back(s.position);
  plan_.assignment = assign_vehicles(plan_.zones, *map_, pos, config_.spare_vehicles_explore);
  plan_.global_max_uncertainty = max_uncertainty_;
  phase_ = Phase::kExploitation;
  zone_targets_ = plan_.zones.cells;
  if (config_.targets_in_safe_area)
    for (auto& r : zone_targets_) r = keeper_.safe_subset(r);
  guidance_.resize(1 + plan_.zones.size());
  zone_positions_.assign(plan_.zones.size(), {});
  for (int k = 0; k < plan_.zones.size(); ++k) {
    Guidance& g = guidance_[1 + k];
    g.swarm = k;
    g.coeff = config_.exploit;
    g.inertia = config_.inertia;
    g.max_mean = map_->water_position(plan_.zones.centre[k]);
    g.max_uncertainty = max_uncertainty_;
    g.version = 1;
  }
  if (has_spare_vehicles()) {
    // The spare vehicles explore on, pulled by no personal best: theirs lies where the fleet has
    // been, and c1 held a spare near it, away from the parts the exploration never reached.
    guidance_[0].coeff.c1 = 0.0;
    ++guidance_[0].version;
  }
  update_zone_bests();
}

void MissionServer::on_state(const VehicleState& s) {
  if (s.vehicle < 0 || s.vehicle >= v_) return;
  if (states_.size() != static_cast<std::size_t>(v_)) states_.resize(v_);
  states_[s.vehicle] = s;
  dist_[s.vehicle] = s.distance;
  if (leads_fleet(s.vehicle)) {
    fleet_best_.update(s);
    guidance_[0].gbest = fleet_best_.position;
  }
  update_zone_bests();
}

bool MissionServer::leads_fleet(int vehicle) const {
  return phase_ != Phase::kExploitation ||
         (vehicle >= 0 && vehicle < static_cast<int>(plan_.assignment.size()) && plan_.assignment[vehicle] < 0);
}

bool MissionServer::exploration_over() const {
  return config_.two_phase() && phase_ == Phase::kExploration &&
         max_of(dist_) >= config_.exploration_distance;
}

void MissionServer::begin_exploitation() {
  if (phase_ == Phase::kExploration && config_.two_phase()) switch_phase();
}

bool MissionServer::all_done() const {
  return states_.size() == static_cast<std::size_t>(v_) && all_finished(states_);
}

ZoneModel MissionServer::resolved(const ZoneModel& m) {
  if (!m.relative) return m;
  if (!has_reference_ || reference_of_ != central_samples_.size()) {
    exploration_model(*map_, config_.gp, central_samples_, reference_mean_, reference_sd_);
    reference_of_ = central_samples_.size();
    has_reference_ = true;
  }
  ZoneModel z = m;
  auto absolute = [&](std::vector<double>& mean, std::vector<double>& sd, std::size_t k) {
    if (k >= reference_mean_.size() || mean.size() != z.cells.size() || sd.size() != z.cells.size())
      throw std::invalid_argument("zone " + std::to_string(m.zone) + ": model of parameter " + std::to_string(k) +
                                  " does not match the mission's parameters or the zone's cells");
    for (std::size_t j = 0; j < z.cells.size(); ++j) {
      mean[j] += reference_mean_[k].at(z.cells[j]);
      sd[j] = std::max(0.0, reference_sd_[k].at(z.cells[j]) + sd[j]);
    }
  };
  absolute(z.mean, z.stddev, 0);
  for (std::size_t k = 0; k < z.extra.size(); ++k) absolute(z.extra[k].mean, z.extra[k].stddev, k + 1);
  z.relative = false;
  return z;
}

std::string MissionServer::decode_codes(ZoneModel& m) const {
  if (!predictive(m.coding.encoding) || !m.mean.empty() || m.cells.empty()) return "";
  try {
    const GridNeighbours nb = grid_neighbours(*map_, m.cells);
    auto decode = [&nb](std::vector<double>& mean, std::vector<double>& sd, const EncodedGrid& mc, const EncodedGrid& sc) {
      mean = decode_grid(mc, &nb);
      sd = decode_grid(sc, &nb);
    };
    decode(m.mean, m.stddev, m.mean_code, m.std_code);
    for (ModelLayer& l : m.extra) decode(l.mean, l.stddev, l.mean_code, l.std_code);
  } catch (const std::exception& e) {
    m.mean.clear();
    m.stddev.clear();
    return "zone " + std::to_string(m.zone) + "'s p8-delta model does not decode on this map: " + e.what();
  }
  return "";
}

void MissionServer::on_zone_model(const ZoneModel& in) {
  ZoneModel m = resolved(in);
  for (auto& z : zone_models_)
    if (z.zone == m.zone) {
      z = std::move(m);
      return;
    }
  zone_models_.push_back(std::move(m));
}

std::vector<Vec2> MissionServer::zone_drifts() {
  std::vector<Vec2> out;
  if (!config_.gp.drift_estimate) return out;
  const ActionZones& zones = zone_plan().zones;
  for (int k = 0; k < zones.size(); ++k) {
    const ZoneModel* model = nullptr;
    for (const ZoneModel& z : zone_models_)
      if (z.zone == k) model = &z;
    out.push_back(model ? model->drift
                        : zone_drift(*map_, central_->taken_samples(), zones.zone_of, k, config_.gp, central_->length_scale()));
  }
  return out;
}

std::vector<CurrentEvidence> MissionServer::current_evidence() const {
  std::vector<CurrentEvidence> out;
  for (const ZoneModel& z : zone_models_)
    if (!z.current_profile.empty()) out.push_back({z.zone, z.current, z.current_gain, z.current_profile});
  std::sort(out.begin(), out.end(), [](const CurrentEvidence& a, const CurrentEvidence& b) { return a.zone < b.zone; });
  return out;
}

void MissionServer::final_map(std::vector<double>& mean, std::vector<double>& stddev) {
  if (config_.gp.drift_estimate) {  // the central model where the field is at the end
    central_->refresh_drift();
    double end = 0.0;
    for (const auto& st : states_) end = std::max(end, st.distance);
    for (const ZoneModel& z : zone_models_) end = std::max(end, z.clock);
    // Federated, the central learner saw the exploration only (its estimate missed the current
    // in some real-time runs), each zone node the exploration and its zone: the current is the
    // one the nodes' estimates and likelihood profiles support best (fuse_drift). Tried before:
    // the estimate most learners agreed on, ties to the larger gain (two loaded CI runs: 0.145
    // m/s at 93 degrees, and 0, for 0.1 m/s at 45, where all the mission's samples gave the
    // current exactly); the component-wise median (dragged off by two poor zones of four); the
    // largest gain alone (a spurious zone estimate won on a static truth); the summed profiles'
    // best grid point and the estimates within one step of it (the peak is narrower than a step:
    // a neighbouring grid point won, 0.054 m/s off in a loaded CI run, and a slow current inside
    // the first ring had no grid gain above zero, fused to none).
    if (config_.federated() && !zone_models_.empty()) {
      const std::vector<CurrentEvidence> evidence = current_evidence();  // in zone order
      std::vector<DriftEvidence> ev;
      for (const CurrentEvidence& e : evidence) ev.push_back({e.current, e.gain, &e.profile});
      double gain = 0.0;
      const Vec2 v = fuse_drift(config_.gp, ev, &gain);
      if (!ev.empty()) central_->impose_drift(v, gain);
    }
    central_->advance_to(end);
  }
  central_->predict_lake(0, mean, stddev);
  if (config_.federated() && !zone_models_.empty())
    fuse_models(config_.fusion, zone_models_, mean, stddev, config_.gp.noise * 1e-3);
}

void MissionServer::final_maps(std::vector<std::vector<double>>& mean, std::vector<std::vector<double>>& stddev) {
  const int K = central_->num_parameters();
  mean.assign(static_cast<std::size_t>(K), {});
  stddev.assign(static_cast<std::size_t>(K), {});
  final_map(mean[0], stddev[0]);
  for (int k = 1; k < K; ++k) {
    central_->predict_lake(k, mean[k], stddev[k]);
    if (!config_.federated() || zone_models_.empty()) continue;
    std::vector<ZoneModel> layer;
    for (const ZoneModel& z : zone_models_) layer.push_back(parameter_model(z, k));
    fuse_models(config_.fusion, layer, mean[k], stddev[k], config_.gp.noise * 1e-3);
  }
}

std::vector<double> MissionServer::current_mean(const std::vector<ZoneModel>& zone_models) {
  if (zone_models.empty()) return central_->mean_on_lake(0);
  std::vector<ZoneModel> absolute;
  for (const ZoneModel& z : zone_models) absolute.push_back(resolved(z));
  std::vector<double> mean, sd;
  central_->predict_lake(0, mean, sd);
  fuse_models(config_.fusion, absolute, mean, sd, config_.gp.noise * 1e-3);
  return mean;
}

}  // namespace aquafel
