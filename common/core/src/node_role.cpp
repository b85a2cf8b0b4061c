#include "aquafel/core/node_role.hpp"

#include <algorithm>
#include <utility>

#include "aquafel/core/codec.hpp"

namespace aquafel {
namespace {
constexpr char kSampleRecord = 'Z';  // a zone sample, learned
constexpr char kEventRecord = 'E';   // end of a sampling event: tick, report
constexpr char kStatesRecord = 'M';  // the fleet's states a move or switch was answered with
constexpr char kRefusedRecord = 'X'; // a zone sample, refused (counted, acknowledged)
}  // namespace

NodeRole::NodeRole(const LakeMap& map, const MissionConfig& mission, int zone, NodeRoleConfig config,
                   Journal* journal)
    : map_(&map),
      mission_(mission),
      zone_(zone),
      config_(config),
      journal_(journal),
      node_(map, mission, zone),
      link_({RoleKind::kNode, zone}, config.boot, config.protocol),
      states_(mission.vehicles) {
  if (zone < 0 || zone >= mission.vehicles)
    throw std::invalid_argument("zone " + std::to_string(zone) + " cannot exist with " +
                                std::to_string(mission.vehicles) + " vehicles (zones 0.." +
                                std::to_string(mission.vehicles - 1) + ")");
  for (int v = 0; v < mission.vehicles; ++v) states_[v].vehicle = v;
}

void NodeRole::start(double now, Outbox& out) {
  if (journal_) replay_ = journal_->records();
  link_.start(now, out);
  next_wake_ = now;
}

void NodeRole::on_busy(double seconds) { link_.on_busy(seconds); }

void NodeRole::stop(double now, Outbox& out) {
  (void)now;
  out.send(Bye{address(), config_.boot});
  finished_ = true;
}

void NodeRole::journal(char tag, const Sample* s) {
  if (!journal_) return;
  codec::Writer w;
  w.put(tag);
  if (s) w.put(*s);
  journal_->append(w.str());
}

void NodeRole::activate(const ZonePlan& plan, const ExplorationData& data, double now) {
  (void)now;
  if (zone_ >= plan.zones.size()) {
    idle_ = true;
    log("the plan has " + std::to_string(plan.zones.size()) + " zones: zone node " + std::to_string(zone_) +
        " stays idle");
    return;
  }
  for (const Sample& s : data.samples) node_.on_exploration_sample(s);
  node_.on_plan(plan);
  active_ = true;
  // A restarted node: learn again what it had learned (and acknowledged) before.
  std::set<std::tuple<int, std::uint32_t, std::uint64_t>> replayed;
  for (const std::string& rec : replay_) {
    codec::Reader r(rec);
    const char tag = r.get<char>("tag");
    if (tag == kSampleRecord) {
      const Sample s = r.sample();
      node_.on_sample(s);
      seen_.insert(std::make_tuple(s.vehicle, s.boot, s.seq));
      replayed.insert(std::make_tuple(s.vehicle, s.boot, s.seq));
      learned_.insert({s.vehicle, s.tick});
    } else if (tag == kRefusedRecord) {
      const Sample s = r.sample();
      seen_.insert(std::make_tuple(s.vehicle, s.boot, s.seq));
      replayed.insert(std::make_tuple(s.vehicle, s.boot, s.seq));
      learned_.insert({s.vehicle, s.tick});
      ++refused_samples_;
    } else if (tag == kStatesRecord) {
      std::vector<VehicleState> st(r.get<std::uint64_t>("states"));
      for (auto& x : st) x = r.state();
      node_.on_states(st);
    } else if (tag == kEventRecord) {
      const auto tick = r.get<std::int64_t>("tick");
      reports_[tick] = node_.end_sampling_event();
      reports_[tick].learner = zone_;
    }
  }
  // Samples that arrived before the journal was replayed may be ones it already holds.
  const auto before = mine_.size();
  mine_.erase(std::remove_if(mine_.begin(), mine_.end(),
                             [&](const Sample& s) { return replayed.count({s.vehicle, s.boot, s.seq}) > 0; }),
              mine_.end());
  duplicates_ += static_cast<long>(before - mine_.size());
  if (!replay_.empty()) log("rebuilt from the journal: " + std::to_string(node_.num_samples()) + " samples");
  replay_.clear();
  log("zone " + std::to_string(zone_) + ": " + std::to_string(node_.members().size()) + " vehicles, " +
      std::to_string(data.samples.size()) + " exploration samples");
}

void NodeRole::learn(const Sample& s, Outbox& out) {
  if (node_.on_sample(s)) {
    journal(kSampleRecord, &s);
  } else {
    journal(kRefusedRecord, &s);
    ++refused_samples_;
    log("sample rejected: " + node_.last_rejection());
  }
  learned_.insert({s.vehicle, s.tick});
  out.send(SampleAck{zone_, s.vehicle, s.boot, {s.seq}});
}

// The answer to a FINISH that collects the models (real time's first FINISH only drains the
// vehicles' outboxes: a model sent then could miss samples still on their way).
void NodeRole::send_model(const Command& c, Outbox& out) {
  if (c.count != Command::kCollectModels) return;
  out.send(ZoneModelMsg{c.tick, node_.model(mission_.zone_models_whole_lake), node_.accepted(), refused_samples_});
  model_sent_ = true;
}

void NodeRole::answer(std::int64_t tick, const FitReport& r, Outbox& out) {
  FitReport rep = r;
  rep.learner = zone_;
  rep.refused = refused_samples_;
  out.send(GuidanceMsg{tick, node_.guidance(), zone_, config_.boot});
  out.send(FitReportMsg{tick, rep});
  last_report_ = rep;
  answered_ = tick;
}

void NodeRole::on_message(const Message& m, double now, Outbox& out) {
  if (finished_) return;
  if (const auto* hb = std::get_if<Heartbeat>(&m)) {
    if (hb->from.role == RoleKind::kServer) link_.on_heartbeat(*hb, now, out);  // restarted: join again
    return;
  }
  if (const auto* w = std::get_if<Welcome>(&m)) {
    if (!link_.on_welcome(*w, now)) return;
    if (std::find(w->server_zones.begin(), w->server_zones.end(), zone_) != w->server_zones.end()) {
      log("the server took this zone over while the node was away: leaving");
      finished_ = true;
      out.send(Bye{address(), config_.boot});
    }
    return;
  }
  if (const auto* p = std::get_if<PlanMsg>(&m)) {
    link_.heard(now);
    if (!plan_ || p->tick > plan_->tick) {
      PlanMsg full = *p;
      if (const std::string problem = complete_zone_plan(*map_, mission_.vehicles, full.plan); !problem.empty()) {
        log(problem + ": ignored");
        return;
      }
      plan_ = std::move(full);
    }
  } else if (const auto* d = std::get_if<ExplorationData>(&m)) {
    link_.heard(now);
    const bool ours = d->zone == zone_ || d->zone == ExplorationData::kEveryZone;
    if (ours && (!data_ || d->tick > data_->tick)) data_ = *d;
  } else if (const auto* st = std::get_if<VehicleState>(&m)) {
    if (st->vehicle < 0 || st->vehicle >= mission_.vehicles) return;
    states_[st->vehicle] = *st;
    states_at_[st->tick].insert(st->vehicle);
    changed_ = true;
  } else if (const auto* sm = std::get_if<SampleMsg>(&m)) {
    if (sm->learner != zone_) return;
    const Sample& s = sm->sample;
    const auto key = std::make_tuple(s.vehicle, s.boot, s.seq);
    if (seen_.count(key)) {
      ++duplicates_;
      if (learned_.count({s.vehicle, s.tick})) out.send(SampleAck{zone_, s.vehicle, s.boot, {s.seq}});
      return;
    }
    seen_.insert(key);
    mine_.push_back(s);
  } else if (const auto* c = std::get_if<Command>(&m)) {
    link_.heard(now);
    if (std::find(c->server_zones.begin(), c->server_zones.end(), zone_) != c->server_zones.end()) {
      log("the server learns zone " + std::to_string(zone_) + " now: leaving");
      finished_ = true;
      out.send(Bye{address(), config_.boot});
      return;
    }
    if (c->kind == CommandKind::kShutdown) {
      log("mission over: " + std::to_string(node_.num_fits()) + " fits, " + std::to_string(node_.num_samples()) +
          " samples in the zone model, " + std::to_string(node_.rejected_samples()) + " rejected");
      out.send(Bye{address(), config_.boot});
      finished_ = true;
      return;
    }
    if (!cmd_ || c->tick >= cmd_->tick) cmd_ = *c;
  } else {
    return;
  }
  if (!active_ && !idle_ && plan_ && data_ && data_->tick == plan_->tick) {
    activate(plan_->plan, *data_, now);
    if (!config_.lockstep) {
      FitReport ack;
      ack.learner = zone_;
      out.send(FitReportMsg{-1, ack});  // real time: the plan arrived
    }
  } else if (!active_ && !idle_ && plan_ && zone_ >= plan_->plan.zones.size()) {
    idle_ = true;
  }
  if (config_.lockstep) {
    try_answer(now, out);
  } else if (active_) {
    realtime_time(now, out);
  }
}

void NodeRole::try_answer(double now, Outbox& out) {
  (void)now;
  if (!cmd_) return;
  const Command& c = *cmd_;
  if (c.tick == answered_) {
    if (c.attempt > 0 && awaits(c, address()) && std::exchange(cmd_->attempt, 0) > 0) {  // our answer was lost
      if (c.kind == CommandKind::kFinish)
        send_model(c, out);
      else
        answer(c.tick, last_report_, out);
    }
    return;
  }
  if (c.attempt > 0 && active_ && answered_ >= 0 && c.tick > answered_) {
    // A repeat of a command we cannot answer yet: a vehicle may be waiting for our last guidance.
    out.send(GuidanceMsg{answered_, node_.guidance(), zone_, config_.boot});
    cmd_->attempt = 0;
  }
  if (c.tick < answered_ || !active_) {
    if (c.kind == CommandKind::kSwitch && idle_) answered_ = c.tick;
    return;
  }
  auto lost = [&](int v) {
    return std::find(c.lost_vehicles.begin(), c.lost_vehicles.end(), v) != c.lost_vehicles.end();
  };
  // The zone's guidance follows its own vehicles only (zone_best over the members), so their
  // states are all it waits for: a node started with the plan may know no other vehicle.
  auto states_complete = [&]() {
    const auto& got = states_at_[c.tick];
    for (int v = 0; v < mission_.vehicles; ++v)
      if (node_.is_member(v) && !lost(v) && !got.count(v)) return false;
    return true;
  };
  switch (c.kind) {
    case CommandKind::kSample: {
      auto rit = reports_.find(c.tick);
      if (rit != reports_.end()) {  // answered before a restart (journal)
        answer(c.tick, rit->second, out);
        return;
      }
      for (int v : c.sample_vehicles) {
        if (!node_.is_member(v) || lost(v) || learned_.count({v, c.tick})) continue;
        const bool have = std::any_of(mine_.begin(), mine_.end(), [&](const Sample& s) {
          return s.vehicle == v && s.tick == c.tick;
        });
        if (!have) return;
      }
      std::vector<Sample> now_learn;
      std::vector<Sample> later;
      for (const Sample& s : mine_) (s.tick <= c.tick ? now_learn : later).push_back(s);
      mine_ = std::move(later);
      std::stable_sort(now_learn.begin(), now_learn.end(), [](const Sample& a, const Sample& b) {
        return a.tick != b.tick ? a.tick < b.tick : a.vehicle < b.vehicle;
      });
      for (const Sample& s : now_learn) learn(s, out);
      FitReport r = node_.end_sampling_event();
      if (journal_) {
        codec::Writer w;
        w.put(kEventRecord);
        w.put(c.tick);
        journal_->append(w.str());
      }
      answer(c.tick, r, out);
      break;
    }
    case CommandKind::kMove:
    case CommandKind::kSwitch:
      if (!states_complete()) return;
      node_.on_states(states_);
      if (journal_) {
        codec::Writer w;
        w.put(kStatesRecord);
        w.put<std::uint64_t>(states_.size());
        for (const auto& st : states_) w.put(st);
        journal_->append(w.str());
      }
      answer(c.tick, FitReport{}, out);
      break;
    case CommandKind::kFinish:
      send_model(c, out);
      answered_ = c.tick;
      break;
    case CommandKind::kShutdown: break;
  }
  // States of ticks long past are not needed any more.
  while (!states_at_.empty() && states_at_.begin()->first < c.tick - 2) states_at_.erase(states_at_.begin());
}

void NodeRole::realtime_time(double now, Outbox& out) {
  bool learned = false;
  for (const Sample& s : mine_) {
    learn(s, out);
    FitReport r = node_.end_sampling_event();
    r.learner = zone_;
    r.total = node_.accepted();
    r.refused = refused_samples_;
    out.send(FitReportMsg{stamp(), r});
    learned = true;
  }
  mine_.clear();
  if (changed_) {
    node_.on_states(states_);
    changed_ = false;
  }
  if (cmd_ && cmd_->kind == CommandKind::kFinish && answered_ != cmd_->tick) {
    send_model(*cmd_, out);
    answered_ = cmd_->tick;
  } else if (cmd_ && cmd_->kind == CommandKind::kFinish && cmd_->attempt > 0 && awaits(*cmd_, address()) &&
             std::exchange(cmd_->attempt, 0) > 0) {
    send_model(*cmd_, out);
  }
  if (((learned || node_.guidance().version != published_version_) && now - last_guidance_ >= 0.02) ||
      now - last_guidance_ >= config_.guidance_period_s) {
    out.send(GuidanceMsg{stamp(), node_.guidance(), zone_, config_.boot});
    published_version_ = node_.guidance().version;
    last_guidance_ = now;
  }
}

void NodeRole::on_time(double now, Outbox& out) {
  if (finished_) return;
  if (model_sent_ && link_.over_after_finish(now)) {  // as a vehicle's (VehicleRole::on_time)
    log("mission over: the server has been silent for " + std::to_string(link_.silent_for(now)) +
        " s since this node sent its zone model");
    out.send(Bye{address(), config_.boot});
    finished_ = true;
    return;
  }
  if (!link_.tick(now, out, &failure_)) {
    log(failure_);
    finished_ = true;
    return;
  }
  if (!config_.lockstep && active_) realtime_time(now, out);
  next_wake_ = link_.next_wake();
  if (!config_.lockstep && active_) next_wake_ = std::min(next_wake_, last_guidance_ + config_.guidance_period_s);
  next_wake_ = std::max(next_wake_, now + 1e-3);
}

}  // namespace aquafel
