#include "aquafel/core/zone_node.hpp"

#include <algorithm>

#include "aquafel/core/water_keeper.hpp"

#include "aquafel/core/server.hpp"
#include "aquafel/core/swarm_guide.hpp"

namespace aquafel {

ZoneNode::ZoneNode(const LakeMap& map, const MissionConfig& config, int zone)
    : map_(&map), config_(config), zone_(zone), screen_(plausibility_of(config)) {
  guidance_.swarm = zone;
  pending_.learner = zone;
}

bool ZoneNode::refuse(const std::string& code, const std::string& why) {
  ++rejected_;
  ++rejections_[code];
  last_rejection_ = why;
  return false;
}

bool ZoneNode::on_exploration_sample(const Sample& s) {
  // The server accepted these already; the range is checked again, the speed is not (the
  // exploration data set is in the server's arrival order, not per vehicle).
  auto verdict = classify_sample(*map_, config_.vehicles, s, config_.gp.num_parameters());
  if (verdict.first.empty()) verdict = SampleScreen(PlausibilityConfig{config_.sensor_range_set, config_.sensor_range_lo,
                                                                       config_.sensor_range_hi, 0.0, 0.0})
                                           .check(s);
  if (!verdict.first.empty()) return refuse(verdict.first, verdict.second);
  prior_.push_back(s);
  return true;
}

void ZoneNode::on_plan(const ZonePlan& plan) {
  cells_ = plan.zones.cells.at(zone_);
  members_.clear();
  for (int v = 0; v < static_cast<int>(plan.assignment.size()); ++v)
    if (plan.assignment[v] == zone_) members_.push_back(v);
  const std::vector<int> region =
      config_.targets_in_safe_area ? WaterKeeper(*map_, config_.projection).safe_subset(cells_) : cells_;
  learner_ = std::make_unique<Learner>(*map_, config_.gp, region);
  for (const Sample& s : prior_) learner_->add(s);
  if (relative_encoding(config_.model_coding.encoding)) {
    // q8-delta's (p8-delta's) reference now (one fit), not at FINISH, where it would delay the lock-step answer.
    exploration_model(*map_, config_.gp, prior_, reference_mean_, reference_sd_);
    reference_of_ = prior_.size();
    has_reference_ = true;
  }
  guidance_.coeff = config_.exploit;
  guidance_.inertia = config_.inertia;
  guidance_.max_mean = map_->water_position(plan.zones.centre.at(zone_));
  guidance_.max_uncertainty = plan.global_max_uncertainty;
  guidance_.version = 1;
}

bool ZoneNode::is_member(int vehicle) const {
  return std::find(members_.begin(), members_.end(), vehicle) != members_.end();
}

bool ZoneNode::on_sample(const Sample& s) {
  if (!learner_) return refuse(reason::kBeforePlan, "sample before the zone plan from vehicle " + std::to_string(s.vehicle));
  if (!is_member(s.vehicle))
    return refuse(reason::kNotMember, "sample from vehicle " + std::to_string(s.vehicle) + " which is not in zone " +
                                          std::to_string(zone_));
  auto verdict = classify_sample(*map_, config_.vehicles, s, config_.gp.num_parameters());
  if (verdict.first.empty()) verdict = screen_.check(s);
  if (!verdict.first.empty()) return refuse(verdict.first, verdict.second);
  screen_.accept(s);
  zone_positions_.push_back(s.position);
  const double ls = learner_->add_and_fit(s);
  ++accepted_;
  pending_.vehicles.push_back(s.vehicle);
  pending_.length_scales.push_back(ls);
  ++pending_.fits;
  return true;
}

FitReport ZoneNode::end_sampling_event() {
  FitReport r = std::move(pending_);
  pending_ = FitReport{};
  pending_.learner = zone_;
  if (learner_ && r.fits > 0) {
    const Learner::Maxima m = learner_->update_maxima();
    guidance_.max_mean = map_->water_position(m.max_mean);
    guidance_.max_uncertainty = map_->water_position(m.max_uncertainty);
    guidance_.coeff = zone_coefficients(config_, zone_positions_, guidance_.max_mean);
    ++guidance_.version;
  }
  return r;
}

void ZoneNode::on_states(const std::vector<VehicleState>& states) {
  Vec2 best;
  if (zone_best(states, members_, config_.zone_best, &best)) {
    if (!(best == guidance_.gbest)) ++guidance_.version;
    guidance_.gbest = best;
  }
}

ZoneModel ZoneNode::model(bool whole_lake) {
  ZoneModel z;
  z.zone = zone_;
  if (!learner_) return z;
  if (whole_lake) {
    z.cells.resize(map_->num_water());
    for (int i = 0; i < map_->num_water(); ++i) z.cells[i] = i;
  } else {
    z.cells = cells_;
  }
  // The evidence for the lake's current from every sample the node has, estimated now (the
  // learner's last estimate may be from a quarter fewer); the model takes it only if it is
  // clearly better (rebuilt with every fresh estimate, a zone's map got worse: paper truth
  // 1000004 at 0.02 m/s, zone MSE 0.023 against 0.0012).
  DriftEstimate fresh;
  learner_->refresh_drift(&fresh);
  learner_->predict_cells(0, z.cells, z.mean, z.stddev);
  z.extra.resize(static_cast<std::size_t>(learner_->num_parameters() - 1));
  for (std::size_t k = 0; k < z.extra.size(); ++k)
    learner_->predict_cells(static_cast<int>(k + 1), z.cells, z.extra[k].mean, z.extra[k].stddev);
  if (config_.gp.drift_estimate) {
    std::vector<int> zone_of(map_->num_water(), -1);
    for (int i : cells_) zone_of[i] = zone_;
    z.clock = learner_->clock();
    z.drift = zone_drift(*map_, learner_->taken_samples(), zone_of, zone_, config_.gp, learner_->length_scale(),
                         &z.drift_gain);
    z.current = fresh.drift;
    z.current_gain = fresh.gain;
    z.current_profile = std::move(fresh.profile);
  }
  encode(z);
  return z;
}

void ZoneNode::encode(ZoneModel& z) {
  // The model grid's wire encoding, applied here (encode + decode) so every transport agrees; the
  // DDS edge writes the codes kept in the model.
  const ModelCoding c = config_.model_coding;
  z.coding = c;
  if (c.encoding == ModelEncoding::kFloat64) return;
  if (relative_encoding(c.encoding)) {
    if (!has_reference_ || reference_of_ != prior_.size()) {
      exploration_model(*map_, config_.gp, prior_, reference_mean_, reference_sd_);
      reference_of_ = prior_.size();
      has_reference_ = true;
    }
    auto relative = [&](std::vector<double>& mean, std::vector<double>& sd, std::size_t k) {
      for (std::size_t j = 0; j < z.cells.size(); ++j) {
        mean[j] -= reference_mean_.at(k).at(z.cells[j]);
        sd[j] -= reference_sd_.at(k).at(z.cells[j]);
      }
    };
    relative(z.mean, z.stddev, 0);
    for (std::size_t k = 0; k < z.extra.size(); ++k) relative(z.extra[k].mean, z.extra[k].stddev, k + 1);
    z.relative = true;
  }
  const bool p8 = predictive(c.encoding);
  const GridNeighbours nb = p8 ? grid_neighbours(*map_, z.cells) : GridNeighbours{};
  const GridNeighbours* on_map = p8 ? &nb : nullptr;
  // p8-delta: the std at q8's step (1/255 of its range), the mean as fine as its predictions
  // allow. The mean's step is what the peak error pays for (q8-delta's cost it 13 %); a finer std
  // moved nothing measurable and cost bytes (docs/benchmarks.md, "Compact zone models").
  auto q8_step = [](const std::vector<double>& v) {
    if (v.empty()) return 0.0;
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    return (*hi - *lo) / 255.0;
  };
  auto code = [&](std::vector<double>& mean, std::vector<double>& sd, EncodedGrid& mc, EncodedGrid& sc) {
    mc = encode_grid(mean, c.encoding, on_map);
    sc = encode_grid(sd, c.encoding, on_map, p8 ? q8_step(sd) : 0.0);
    mean = decode_grid(mc, on_map);
    sd = decode_grid(sc, on_map);
  };
  code(z.mean, z.stddev, z.mean_code, z.std_code);
  for (ModelLayer& l : z.extra) code(l.mean, l.stddev, l.mean_code, l.std_code);
}

}  // namespace aquafel
