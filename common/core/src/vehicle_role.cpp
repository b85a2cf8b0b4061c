#include "aquafel/core/vehicle_role.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "aquafel/core/codec.hpp"

namespace aquafel {

namespace {
// The durable outbox's records.
constexpr char kTakenRecord = 'S';  // [learner i32][sample]: appended (synced) before it is sent
constexpr char kAckRecord = 'A';    // [boot u32][seqs]: what a learner acknowledged (unsynced)
constexpr char kClockRecord = 'C';  // [t0 f64]: real time, the wall clock where the mission clock is 0
}  // namespace

VehicleRole::HeldSamples VehicleRole::held_in(const Journal& journal, const std::function<void(const Sample&)>& every,
                                              std::optional<double>* clock_origin) {
  HeldSamples held;
  for (const std::string& rec : journal.records()) {
    codec::Reader r(rec);
    const auto kind = r.get<char>("record kind");
    if (kind == kTakenRecord) {
      const auto learner = r.get<std::int32_t>("learner");
      const Sample s = r.sample();
      held[{s.boot, s.seq}] = Held{s, learner};
      if (every) every(s);
    } else if (kind == kAckRecord) {
      const auto boot = r.get<std::uint32_t>("boot");
      for (auto seq : r.get_vector<std::uint64_t>("seqs")) held.erase({boot, seq});
    } else if (kind == kClockRecord) {
      const double t0 = r.get<double>("clock origin");
      if (clock_origin) *clock_origin = t0;
    } else {
      throw std::runtime_error(std::string("vehicle journal: unknown record kind '") + kind + "'");
    }
  }
  return held;
}

VehicleRole::VehicleRole(int id, std::unique_ptr<VehicleAgent> agent, int fleet, bool federated,
                         VehicleRoleConfig config, VehicleIo* io, Journal* journal)
    : id_(id),
      agent_(std::move(agent)),
      fleet_(fleet),
      federated_(federated),
      config_(config),
      io_(io),
      link_({RoleKind::kVehicle, id}, config.boot, config.protocol),
      watchdog_(config.guidance_timeout_s),
      ls_(config.length_scale) {
  journal_ = journal;
  if (id < 0 || id >= fleet)
    throw std::invalid_argument("vehicle id " + std::to_string(id) + " is outside the fleet of " +
                                std::to_string(fleet) + " (ids 0.." + std::to_string(fleet - 1) + ")");
}

int VehicleRole::swarm() const { return exploiting_ && plan_ ? plan_->assignment.at(id_) : -1; }

int VehicleRole::learner() const {
  const int k = swarm();
  if (!federated_ || k < 0 || server_zones_.count(k)) return -1;
  return k;
}

void VehicleRole::start(double now, Outbox& out) {
  if (journal_) {
    // The durable outbox: samples an earlier boot took and no learner acknowledged go out again
    // (learners deduplicate), so a crash between taking a sample and its acknowledgement loses
    // nothing. A crash may fall between the journal's append and the sample store's record.
    auto recovered = [this](const Sample& s) {
      if (on_sample_recovered) on_sample_recovered(s);
    };
    const HeldSamples held = held_in(*journal_, recovered, &clock_origin_);
    for (const auto& [key, h] : held)
      if (key.first != config_.boot) outbox_[key] = Pending{h.sample, h.learner, -kNever, config_.protocol.resend_s};
    if (!outbox_.empty()) log("resending " + std::to_string(outbox_.size()) + " samples of earlier boots");
  }
  link_.start(now, out);
  next_wake_ = link_.next_wake();
}

void VehicleRole::on_busy(double seconds) { link_.on_busy(seconds); }

void VehicleRole::stop(double now, Outbox& out) {
  (void)now;
  out.send(Bye{address(), config_.boot});
  finished_ = true;
}

void VehicleRole::send_state(Outbox& out) {
  VehicleState s = agent_->state();
  s.tick = config_.lockstep ? answer_tick_ : tick_;
  s.zone = exploiting_ ? swarm() : -1;
  s.unacked = static_cast<int>(outbox_.size());
  s.awaiting_learner = !config_.lockstep && awaiting_learner();
  out.send(s);
}

void VehicleRole::take_and_send(std::int64_t tick, double now, Outbox& out) {
  if (outbox_.size() >= config_.outbox_limit) {
    if (outbox_.size() == config_.outbox_limit)
      log("outbox full (" + std::to_string(outbox_.size()) + " unacknowledged samples): sampling pauses");
    return;
  }
  Sample s = agent_->take_sample(tick);
  s.boot = config_.boot;
  ++taken_;
  const int l = learner();
  if (journal_) {
    codec::Writer w;
    w.put(kTakenRecord);
    w.put<std::int32_t>(l);
    w.put(s);
    journal_->append(w.str());
  }
  outbox_[{s.boot, s.seq}] = Pending{s, l, now, config_.protocol.resend_s};
  if (l >= 0 || (exploiting_ && federated_)) zone_samples_.push_back(s);
  last_sample_ = s;
  last_sample_dist_ = agent_->state().distance;
  if (on_sample_taken)
    on_sample_taken(s, config_.lockstep ? double(tick) : (now - t0_) * config_.time_scale,
                    watchdog_.state() == GuidanceWatchdog::State::kHolding);
  out.send(SampleMsg{l, s});
}

void VehicleRole::resend(double now, Outbox& out, bool all) {
  int budget = all ? 1 << 30 : 64;
  for (auto& [seq, p] : outbox_) {
    if (budget <= 0) break;
    if (!all && now - p.sent < p.wait) continue;
    // A sample of the zone follows its zone's learner (the server after a take-over).
    p.learner = learner_of(p);
    p.sent = now;
    // Back off only from a learner this vehicle has not heard yet (a zone node still joining);
    // one it hears gets its repeats at resend_s (the real-time switch waits answer_s for the
    // exploration samples, at 20 % loss on the bus).
    p.wait = all || learner_heard(p.learner)
                 ? config_.protocol.resend_s
                 : std::min(2.0 * std::max(p.wait, config_.protocol.resend_s), config_.protocol.resend_max_s);
    out.send(SampleMsg{p.learner, p.sample});
    --budget;
  }
}

// The zone's learner is the server now: every sample taken for the zone goes back into the
// outbox for the server, acknowledged by the node or not, and is resent until the server
// acknowledges it (sent once, a fifth were lost at 20 % loss: CI, realtime_loss). What the lost
// node acknowledged stays acknowledged on disk: its journal record is not rewritten.
void VehicleRole::set_server_zones(const std::set<int>& zones, double now, Outbox& out) {
  const int k = swarm();
  const bool moved = k >= 0 && zones.count(k) && !server_zones_.count(k);
  server_zones_ = zones;
  if (!moved) return;
  log("zone " + std::to_string(k) + " is learned by the server now: resending its samples");
  for (const Sample& s : zone_samples_) {
    outbox_[{s.boot, s.seq}] = Pending{s, -1, now, config_.protocol.resend_s};
    out.send(SampleMsg{-1, s});
  }
}

int VehicleRole::learner_of(const Pending& p) const {
  return p.learner >= 0 && server_zones_.count(p.learner) ? -1 : p.learner;
}

// Only a swarm's current learner guides it. In a federated exploitation the server guides a zone
// only once it has taken the zone over (its node was lost): its guidance says so, in real time
// as soon as the first one arrives (lock-step commands say it too). Ticks order the guidance of
// one learner's boot; a new learner or a new boot replaces what was held.
void VehicleRole::on_guidance(const GuidanceMsg& g, double now, Outbox& out) {
  if (g.guidance.version == 0) return;  // a learner's placeholder before it has targets
  const int k = g.guidance.swarm;
  if (g.interim) {
    // The server's stand-in for zone k's node, held only until that node's own guidance comes
    // (which replaces it: another source); it takes nothing over.
    if (!federated_ || k < 0 || server_zones_.count(k) || node_guides(k)) return;
  } else {
    if (federated_ && exploiting_ && k >= 0 && g.learner < 0 && !server_zones_.count(k)) {
      std::set<int> zones = server_zones_;
      zones.insert(k);
      set_server_zones(zones, now, out);
    }
    const int current = federated_ && k >= 0 && !server_zones_.count(k) ? k : -1;
    if (g.learner != current) return;  // a lost node's last words, or a stood-down learner
  }
  // Zone k's node is heard for the first time: what waited for it goes now, not after the
  // backoff's wait (up to resend_max_s).
  const bool node_appears = !g.interim && k >= 0 && g.learner == k && !node_guides(k);
  auto& slot = guidance_[k];
  auto& source = guidance_source_[k];
  const std::pair<int, std::uint32_t> from{g.learner, g.boot};
  if (source != from || g.tick >= slot.first || slot.second.version == 0) {
    slot = {g.tick, g.guidance};
    source = from;
  }
  if (node_appears && k == swarm()) {
    log("zone " + std::to_string(k) + ": its node guides this vehicle (boot " + std::to_string(g.boot) + ")");
    resend(now, out, true);
  }
}

bool VehicleRole::learner_heard(int learner) const { return learner < 0 ? link_.welcomed() : node_guides(learner); }

bool VehicleRole::node_guides(int zone) const {
  const auto it = guidance_source_.find(zone);
  return it != guidance_source_.end() && it->second.first == zone;
}

bool VehicleRole::awaiting_learner() const {
  if (!federated_ || !exploiting_) return false;
  const int k = swarm();
  return k >= 0 && !server_zones_.count(k) && !node_guides(k);
}

const Guidance* VehicleRole::guidance_at_least(std::int64_t tick) const {
  auto it = guidance_.find(swarm());
  if (it != guidance_.end() && it->second.first >= tick) return &it->second.second;
  return nullptr;
}

void VehicleRole::on_message(const Message& m, double now, Outbox& out) {
  if (finished_) return;
  if (const auto* hb = std::get_if<Heartbeat>(&m)) {
    if (hb->from.role == RoleKind::kServer && link_.on_heartbeat(*hb, now, out))
      log("the server restarted: joining again");
    return;
  }
  if (const auto* h = std::get_if<Hello>(&m)) {
    if (h->from.role != RoleKind::kNode) return;
    auto& b = learner_boot_[h->from.id];
    const bool restarted = b != 0 && b != h->boot;
    b = h->boot;
    if (restarted && learner() == h->from.id) resend(now, out, true);  // it lost what it had not stored
    return;
  }
  if (const auto* w = std::get_if<Welcome>(&m)) {
    const bool first = link_.server_boot() == 0;
    if (!link_.on_welcome(*w, now)) return;
    server_zones_ = std::set<int>(w->server_zones.begin(), w->server_zones.end());
    if (first && w->has_state) {
      agent_->resume(w->state);
      answer_tick_ = w->state.tick;
      log("rejoined: resuming at " + std::to_string(w->state.distance) + " cells travelled");
    }
    welcome_exploiting_ = w->exploiting;
    if (config_.lockstep && w->exploiting && plan_ && !exploiting_) {  // rejoined after the switch
      agent_->on_zone_plan(*plan_, config_.zone_memory);
      exploiting_ = true;
    }
    if (config_.lockstep) {
      if (w->tick == 0 || (first && w->has_state)) send_state(out);
    } else if (!started_) {
      started_ = true;
      // A restarted boat rejoining its mission (the server knows its state) keeps the mission
      // clock of its first boot (journaled): the samples' clock and a drifting field go on from
      // where they were, not from 0. Otherwise the mission is new: a new origin, journaled.
      const bool resume = clock_origin_ && first && w->has_state;
      t0_ = resume ? *clock_origin_ : now;
      if (resume) {
        log("the mission clock goes on from an earlier boot: " + std::to_string((now - t0_) * config_.time_scale) +
            " mission s");
      } else if (journal_) {
        codec::Writer cw;
        cw.put(kClockRecord);
        cw.put(t0_);
        journal_->append(cw.str());
      }
      agent_->set_clock((now - t0_) * config_.time_scale / (config_.cell_size_m / config_.speed_mps));
      tick_ = agent_->state().tick;
      if (io_ && io_->has_position_source()) {
        waiting_fix_ = true;
      } else {
        take_and_send(tick_, now, out);
        send_state(out);
      }
    }
    resend(now, out, true);
    return;
  }
  if (const auto* p = std::get_if<PlanMsg>(&m)) {
    link_.heard(now);
    if (p->tick <= plan_tick_) return;
    ZonePlan full = p->plan;
    if (const std::string problem = complete_zone_plan(agent_->keeper().map(), fleet_, full); !problem.empty()) {
      log(problem + ": ignored");
      return;
    }
    plan_ = std::move(full);
    plan_tick_ = p->tick;
    if (!config_.lockstep && !exploiting_) {
      agent_->on_zone_plan(*plan_, config_.zone_memory);
      exploiting_ = true;
      seen_tick_ = -1;
      log("assigned to zone " + std::to_string(swarm()));
      send_state(out);
    } else if (config_.lockstep && exploiting_) {
      // Rejoined after the switch: the plan in force.
      agent_->on_zone_plan(*plan_, config_.zone_memory);
    } else if (config_.lockstep && welcome_exploiting_ && !exploiting_) {
      // A vehicle that (re)joined after the switch: the plan in force.
      agent_->on_zone_plan(*plan_, config_.zone_memory);
      exploiting_ = true;
    }
  } else if (const auto* g = std::get_if<GuidanceMsg>(&m)) {
    on_guidance(*g, now, out);
  } else if (const auto* a = std::get_if<SampleAck>(&m)) {
    if (a->vehicle != id_) return;
    const bool had = !outbox_.empty();
    // Only the sample's learner acknowledges it: a zone node the server took over may still
    // acknowledge what it receives, and the server never counts it.
    std::vector<std::uint64_t> done;
    for (auto seq : a->seqs) {
      auto it = outbox_.find({a->boot, seq});
      if (it == outbox_.end() || learner_of(it->second) != a->learner) continue;
      outbox_.erase(it);
      done.push_back(seq);
    }
    if (journal_ && !done.empty()) {
      codec::Writer w;
      w.put(kAckRecord);
      w.put<std::uint32_t>(a->boot);
      w.put_vector(done);
      journal_->append_unsynced(w.str());
    }
    // Real time, exploring: the server makes the switch once no exploration sample is in flight
    // (VehicleState::unacked), so it hears at once that this outbox emptied.
    if (!config_.lockstep && had && outbox_.empty() && !exploiting_ && started_) send_state(out);
    answer_finish(out);
    return;
  } else if (const auto* fr = std::get_if<FitReportMsg>(&m)) {
    for (std::size_t i = 0; i < fr->report.vehicles.size() && i < fr->report.length_scales.size(); ++i)
      if (fr->report.vehicles[i] == id_) ls_ = fr->report.length_scales[i];
    return;
  } else if (const auto* c = std::get_if<Command>(&m)) {
    link_.heard(now);
    set_server_zones(std::set<int>(c->server_zones.begin(), c->server_zones.end()), now, out);
    lost_nodes_ = std::set<int>(c->lost_nodes.begin(), c->lost_nodes.end());
    if (c->kind == CommandKind::kShutdown) {
      log("mission over: " + std::to_string(agent_->state().distance) + " cells travelled, " +
          std::to_string(taken_) + " samples taken, " + std::to_string(outbox_.size()) + " unacknowledged");
      out.send(Bye{address(), config_.boot});
      finished_ = true;
      return;
    }
    if (!cmd_ || c->tick >= cmd_->tick) cmd_ = *c;
    if (c->kind == CommandKind::kFinish) {
      if (finish_tick_ != c->tick) finish_answered_ = false;
      finish_tick_ = c->tick;
      if (c->attempt > 0 && awaits(*c, address())) finish_answered_ = false;  // our answer was lost
    }
  } else {
    return;
  }
  if (config_.lockstep) lockstep_answer(now, out);
  answer_finish(out);
}

// FINISH is answered (with a state stamped with its tick) once every sample this vehicle took
// is acknowledged: the mission cannot end with a sample still on its way.
void VehicleRole::answer_finish(Outbox& out) {
  if (finish_tick_ < 0 || finish_answered_ || !outbox_.empty()) return;
  VehicleState s = agent_->state();
  s.tick = finish_tick_;
  s.zone = exploiting_ ? swarm() : -1;
  out.send(s);
  finish_answered_ = true;
}

void VehicleRole::lockstep_answer(double now, Outbox& out) {
  if (!cmd_ || !link_.welcomed()) return;
  Command& c = *cmd_;
  const bool repeat = c.attempt > 0 && awaits(c, address());
  switch (c.kind) {
    case CommandKind::kSample: {
      if (std::find(c.sample_vehicles.begin(), c.sample_vehicles.end(), id_) == c.sample_vehicles.end()) return;
      if (sampled_ == c.tick) {
        const std::pair<std::uint32_t, std::uint64_t> key{config_.boot, last_sample_ ? last_sample_->seq : 0};
        if (repeat && last_sample_ && outbox_.count(key)) out.send(SampleMsg{outbox_.at(key).learner, *last_sample_});
      } else {
        take_and_send(c.tick, now, out);
        sampled_ = c.tick;
      }
      break;
    }
    case CommandKind::kMove: {
      if (moved_ == c.tick) {
        if (repeat) send_state(out);
        break;
      }
      const Guidance* g = guidance_at_least(c.tick - 1);
      const int k = swarm();
      if (!g && k >= 0 && lost_nodes_.count(k)) {
        // The zone's learner is lost: go on with the newest guidance there is.
        auto it = guidance_.find(k);
        if (it == guidance_.end()) it = guidance_.find(-1);
        if (it != guidance_.end()) g = &it->second.second;
      }
      if (!g) return;  // wait for it
      agent_->step(*g, c.tick);
      moved_ = c.tick;
      answer_tick_ = c.tick;
      send_state(out);
      break;
    }
    case CommandKind::kSwitch: {
      if (switched_ == c.tick) {
        if (repeat) send_state(out);
        break;
      }
      if (!plan_ || plan_tick_ != c.tick) return;
      agent_->on_zone_plan(*plan_, config_.zone_memory);
      exploiting_ = true;
      switched_ = c.tick;
      answer_tick_ = c.tick;
      log("assigned to zone " + std::to_string(swarm()));
      send_state(out);
      break;
    }
    case CommandKind::kFinish:
    case CommandKind::kShutdown: break;
  }
  c.attempt = 0;  // answered this delivery
}

void VehicleRole::on_time(double now, Outbox& out) {
  if (finished_) return;
  if (finish_answered_ && outbox_.empty() && agent_->state().done && link_.over_after_finish(now)) {
    // Over a slow radio the server's SHUTDOWN (repeated for protocol.bye_s) can miss a boat;
    // the boat then waited server_gone_s and ended with an error, its mission long complete.
    log("mission over: the server has been silent for " + std::to_string(link_.silent_for(now)) +
        " s since this vehicle answered FINISH; " + std::to_string(taken_) + " samples taken, all acknowledged");
    out.send(Bye{address(), config_.boot});
    finished_ = true;
    return;
  }
  if (!link_.tick(now, out, &failure_)) {
    log(failure_);
    finished_ = true;
    return;
  }
  if (link_.welcomed()) resend(now, out, false);
  if (!config_.lockstep && started_) realtime_time(now, out);
  next_wake_ = link_.next_wake();
  if (!outbox_.empty()) next_wake_ = std::min(next_wake_, now + config_.protocol.resend_s);
  if (!config_.lockstep && reported_done_ && finish_tick_ < 0) next_wake_ = std::min(next_wake_, done_state_at_ + config_.protocol.resend_s);
  if (!config_.lockstep && started_ && !agent_->state().done) {
    const double step_wall = t0_ + next_step_ / config_.time_scale;
    next_wake_ = std::min(next_wake_, std::max(step_wall, now + 1e-3));
    next_wake_ = std::min(next_wake_, now + 0.05);  // guidance, failsafe and GPS checks
  }
  next_wake_ = std::max(next_wake_, now + 1e-4);
}

// Real time: a PSO step of d cells takes d * cell / speed mission seconds; the vehicle samples by
// its own rule (distance since its last sample >= lambda * its learner's latest length-scale),
// with the latest guidance it has, and holds position when that guidance is too old.
void VehicleRole::realtime_time(double now, Outbox& out) {
  const double mission = (now - t0_) * config_.time_scale;
  const double cell_s = config_.cell_size_m / config_.speed_mps;
  agent_->set_clock(mission / cell_s);  // a drifting truth moves with mission time, not odometry
  if (io_) io_->mission_time(mission);
  if (waiting_fix_) {
    if (auto p = io_->poll_position()) {
      agent_->observe_position(*p, false);
      waiting_fix_ = false;
      log("first fix at (" + std::to_string(p->x) + ", " + std::to_string(p->y) + ") cells");
      take_and_send(tick_, now, out);
      send_state(out);
    }
    return;
  }
  const int k = swarm();
  auto it = guidance_.find(k);
  if (it != guidance_.end() && (it->second.first != seen_tick_ || it->second.second.version != seen_version_)) {
    seen_tick_ = it->second.first;
    seen_version_ = it->second.second.version;
    const bool was_holding = watchdog_.state() == GuidanceWatchdog::State::kHolding;
    watchdog_.on_guidance(mission);
    if (was_holding) {
      log("failsafe cleared: guidance is back; resending " + std::to_string(outbox_.size()) + " samples");
      if (on_failsafe) on_failsafe(false, now);
      held_cells_.clear();
      resend(now, out, true);
    }
  }
  bool moved = false;
  if (io_ && io_->has_position_source())
    if (auto p = io_->poll_position()) agent_->observe_position(*p), moved = true;
  if (arriving_) {
    // The simulated boat reaches its waypoint only after the travel time: report (and sample)
    // on arrival, so the fleet's odometry grows at the boat's speed, not a step ahead.
    if (mission < next_step_) return;
    arriving_ = false;
    ++tick_;
    if (agent_->state().distance - last_sample_dist_ >= config_.lambda * ls_) take_and_send(tick_, now, out);
    send_state(out);
    reported_done_ = agent_->state().done;
    return;
  }
  if (agent_->state().done) {
    // Repeated until FINISH comes: the server ends the mission on every vehicle's done state,
    // and one lost state left a real-time mission running forever (the in-memory bus at 20 %).
    if (!reported_done_ || (finish_tick_ < 0 && now - done_state_at_ >= config_.protocol.resend_s)) {
      if (!reported_done_) ++tick_;
      send_state(out);
      reported_done_ = true;
      done_state_at_ = now;
    }
    return;
  }
  const auto state = watchdog_.update(mission);
  if (state == GuidanceWatchdog::State::kHolding) {
    if (mission - last_hold_sample_ >= config_.hold_sample_s) {
      if (held_cells_.empty()) {
        log("failsafe: guidance " + std::to_string(watchdog_.age(mission)) + " s old: holding position");
        if (on_failsafe) on_failsafe(true, now);
      }
      if (io_) io_->waypoint(agent_->state().position, true);
      const Cell c = cell_of(agent_->state().position);
      // At most one sample per cell while holding: a boat keeping station adds no information.
      if (held_cells_.insert({c.x, c.y}).second) take_and_send(tick_, now, out);
      send_state(out);
      last_hold_sample_ = mission;
    }
    return;
  }
  if (moved && state == GuidanceWatchdog::State::kNormal) {
    if (agent_->state().distance - last_sample_dist_ >= config_.lambda * ls_) take_and_send(tick_, now, out);
    ++tick_;
    send_state(out);
  }
  if (state != GuidanceWatchdog::State::kNormal || mission < next_step_ || it == guidance_.end()) return;
  const double before = agent_->state().distance;
  if (before - stall_from_ >= config_.stall_cells) {
    stall_from_ = before;
    stall_steps_ = 0;
  } else if (config_.stall_steps > 0 && ++stall_steps_ > config_.stall_steps) {
    log("its swarm holds it still (less than " + std::to_string(config_.stall_cells) + " cells in " +
        std::to_string(config_.stall_steps) + " steps, at " + std::to_string(before * config_.cell_size_m / 1000.0) +
        " km): done where it is");
    agent_->stop();
    return;
  }
  if (io_ && io_->has_position_source()) {
    const Vec2 wp = agent_->plan_step(it->second.second);
    io_->waypoint(wp, false);
    next_step_ = std::max(next_step_, mission) + std::max(1.0, distance(agent_->state().position, wp)) * cell_s;
    ++tick_;
    if (agent_->state().distance - last_sample_dist_ >= config_.lambda * ls_) take_and_send(tick_, now, out);
    send_state(out);
  } else {
    agent_->step(it->second.second, tick_ + 1);
    if (io_) io_->waypoint(agent_->state().position, false);
    next_step_ = std::max(next_step_, mission) + std::max(0.25, agent_->state().distance - before) * cell_s;
    arriving_ = true;
  }
}

}  // namespace aquafel
