#include "aquafel/core/vehicle_agent.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aquafel {

VehicleAgent::VehicleAgent(int id, Vec2 start, const WaterKeeper& keeper, VehicleConfig config,
                           std::uint64_t seed, Sensor& sensor)
    : id_(id), keeper_(&keeper), config_(config), rng_(seed, id, config.stream), sensor_(&sensor) {
  state_.vehicle = id;
  state_.position = keeper.is_safe(start) ? start : keeper.project(start).position;
  // Initial velocity: uniform in [0, vmax) per axis, as in the authors' code.
  state_.velocity = {uniform(config_.vmax), uniform(config_.vmax)};
  state_.reading = fitness_at(state_.position);
  state_.pbest = state_.position;
  state_.pbest_value = state_.reading;
  track_.push_back(state_.position);
  if (config_.motion == Motion::kLawnmower) {
    // Sweep toward the farther side of the water's extent, turn toward the farther other side.
    const LakeMap& m = keeper.map();
    const Vec2 p = state_.position;
    const double sx = (m.max_water_x() - p.x) < (p.x - m.min_water_x()) ? -1.0 : 1.0;
    const double sy = (m.max_water_y() - p.y) < (p.y - m.min_water_y()) ? -1.0 : 1.0;
    if (config_.lawnmower_axis == 0) {
      lane_dir_ = {sx, 0.0};
      turn_dir_ = {sx, sy};
    } else {
      lane_dir_ = {0.0, sy};
      turn_dir_ = {sx, sy};
    }
  }
}

void VehicleAgent::advance_to(Vec2 target) {
  Vec2 from = state_.position;
  Vec2 to = target;
  double d = distance(from, to);
  if (config_.clip_to_budget && state_.distance + d > config_.budget) {
    const double room = std::max(0.0, config_.budget - state_.distance);
    // Shorten the step along the segment; the shortened end is re-projected if needed.
    to = d > 0 ? from + (to - from) * (room / d) : from;
    if (!keeper_->is_safe(to)) to = from;
    d = distance(from, to);
  }
  state_.position = to;
  state_.distance += d;
  if (config_.clip_to_budget && state_.distance >= config_.budget - 1e-9) state_.done = true;
}

Vec2 VehicleAgent::off_land(Vec2 from, Vec2 to) const {
  return config_.keep_off_land ? keeper_->around_land(from, to) : to;
}

Vec2 VehicleAgent::swarm_target(const Guidance& g) {
  const Vec2 x = state_.position;
  const Vec2 un = id_ < static_cast<int>(g.uncertainty_targets.size())
                      ? g.uncertainty_targets[id_]
                      : g.max_uncertainty;
  const Vec2 targets[4] = {state_.pbest, g.gbest, un, g.max_mean};
  const double c[4] = {g.coeff.c1, g.coeff.c2, g.coeff.c3, g.coeff.c4};
  // The authors' order (REFERENCE §5): draws u1x u1y .. u4x u4y, even when c = 0; the velocity is
  // (((t1 + t2) + t3) + t4) + w v, summed in that order so the fleet stream replays their floats.
  rng_.begin_update();
  Vec2 v{0.0, 0.0};
  for (int j = 0; j < 4; ++j) {
    const double ux = uniform(c[j]), uy = uniform(c[j]);
    v.x += ux * (targets[j].x - x.x);
    v.y += uy * (targets[j].y - x.y);
  }
  v.x += g.inertia * state_.velocity.x;
  v.y += g.inertia * state_.velocity.y;
  const Vec2 wanted = x + v;  // where the swarm terms point, before the speed clamp
  v.x = std::clamp(v.x, -config_.vmax, config_.vmax);
  v.y = std::clamp(v.y, -config_.vmax, config_.vmax);
  const Vec2 attempted = x + v;
  if (config_.route_round_islands && keeper_->crosses_island(x, wanted)) {
    // The swarm pulls across an island: a step as long as the clamped one round it.
    const Vec2 to = keeper_->toward(x, keeper_->project(wanted).position, v.norm());
    state_.velocity = keeper_->config().mode == ProjectionMode::kRowShift ? v : to - x;
    return to;
  }
  if (keeper_->config().mode == ProjectionMode::kRowShift) {
    state_.velocity = v;  // the authors' code keeps the velocity
    return off_land(x, keeper_->project(attempted).position);
  }
  Vec2 to = keeper_->slide(x, attempted);
  if (distance(x, to) < 0.25 * std::max(1e-9, v.norm())) ++stalled_;
  else stalled_ = 0;
  if (stalled_ >= 2) to = keeper_->path_step(x, wanted, config_.vmax);  // around the land
  to = off_land(x, to);
  state_.velocity = to - x;
  return to;
}

void VehicleAgent::move_swarm(const Guidance& g) { advance_to(swarm_target(g)); }

Vec2 VehicleAgent::plan_step(const Guidance& g) { return swarm_target(g); }

void VehicleAgent::move_lawnmower() {
  // Boustrophedon (REFERENCE §9): step along the lane; where the next step leaves the safe area,
  // take the fixed diagonal turn step (initial lane direction + lane advance) and reverse.
  const Vec2 c = state_.position;
  Vec2 n = c + lane_dir_ * config_.lawnmower_step;
  if (!keeper_->is_safe(n)) {
    n = c + turn_dir_ * config_.lawnmower_step;
    lane_dir_ = lane_dir_ * -1.0;
    if (!keeper_->is_safe(n)) {
      // The turn leaves the water: once the lane advance runs off the lake, sweep back.
      const Vec2 back = c + Vec2{config_.lawnmower_axis == 0 ? 0.0 : turn_dir_.x,
                                 config_.lawnmower_axis == 0 ? turn_dir_.y : 0.0} *
                                config_.lawnmower_step;
      if (!keeper_->is_safe(back)) {
        if (config_.lawnmower_axis == 0) turn_dir_.y = -turn_dir_.y;
        else turn_dir_.x = -turn_dir_.x;
      }
      n = keeper_->project(n).position;
    }
  }
  advance_to(off_land(c, n));
}

const VehicleState& VehicleAgent::step(const Guidance& g, std::int64_t tick) {
  state_.tick = tick;
  if (state_.done) return state_;
  if (config_.motion == Motion::kSwarm)
    move_swarm(g);
  else
    move_lawnmower();
  state_.reading = fitness_at(state_.position);
  if (state_.reading > state_.pbest_value && (!zone_memory_ || in_own_zone(state_.position))) {
    state_.pbest = state_.position;
    state_.pbest_value = state_.reading;
  }
  track_.push_back(state_.position);
  return state_;
}

void VehicleAgent::observe_position(Vec2 p, bool count) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) return;
  if (count) state_.distance += distance(state_.position, p);
  state_.position = p;
  state_.reading = fitness_at(p);
  if (config_.clip_to_budget && state_.distance >= config_.budget) state_.done = true;
  track_.push_back(p);
}

void VehicleAgent::resume(const VehicleState& s) {
  state_.position = s.position;
  state_.velocity = s.velocity;
  state_.reading = s.reading;
  state_.distance = s.distance;
  state_.pbest = s.pbest;
  state_.pbest_value = s.pbest_value;
  state_.done = s.done;
  state_.tick = s.tick;
  track_.push_back(s.position);
}

bool VehicleAgent::in_own_zone(Vec2 p) const {
  if (zone_of_.empty()) return true;
  const int i = keeper_->map().water_index(cell_of(p));
  return i >= 0 && zone_of_[i] == zone_;
}

void VehicleAgent::on_zone_plan(const ZonePlan& plan, bool zone_memory) {
  if (id_ < 0 || id_ >= static_cast<int>(plan.assignment.size())) return;
  zone_ = plan.assignment[id_];
  state_.zone = zone_;
  zone_memory_ = zone_memory && zone_ >= 0;
  if (!zone_memory_) return;
  zone_of_ = plan.zones.zone_of;
  if (in_own_zone(state_.position)) {
    state_.pbest = state_.position;
    state_.pbest_value = state_.reading;
  } else {
    state_.pbest = keeper_->map().water_position(plan.zones.centre[zone_]);
    state_.pbest_value = -std::numeric_limits<double>::infinity();
  }
}

double VehicleAgent::fitness_at(Vec2 p) {
  if (config_.parameters.empty()) return sensor_->read_at(p, clock());
  const std::vector<double> v = sensor_->read_all(p, clock());
  // A sensor short of values (a probe's missing field) reads NaN: never a personal best.
  if (v.size() != config_.parameters.size()) return std::numeric_limits<double>::quiet_NaN();
  return contamination_index(config_.parameters, v.data(), config_.index_rule);
}

Sample VehicleAgent::take_sample(std::int64_t tick) {
  if (!keeper_->is_safe(state_.position)) state_.position = keeper_->project(state_.position).position;
  Sample s;
  s.vehicle = id_;
  s.seq = seq_++;
  s.tick = tick;
  s.position = state_.position;
  s.clock = clock();
  if (config_.parameters.empty()) {
    s.value = sensor_->read_at(s.position, s.clock);
  } else {
    const std::vector<double> v = sensor_->read_all(s.position, s.clock);
    s.value = v.empty() ? std::numeric_limits<double>::quiet_NaN() : v[0];
    if (!v.empty()) s.extra.assign(v.begin() + 1, v.end());  // a short frame is refused (wrong_value_count)
  }
  if (s.seq == 0 && config_.motion == Motion::kLawnmower && config_.lawnmower_first_sample_shifted) {
    const Vec2 next = state_.position + lane_dir_ * config_.lawnmower_step;
    if (keeper_->map().is_water(next)) s.position = next;  // value of the start, cell of the first step
  }
  return s;
}

}  // namespace aquafel
