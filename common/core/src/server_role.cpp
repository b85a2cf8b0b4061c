#include "aquafel/core/server_role.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "aquafel/core/codec.hpp"

namespace aquafel {
namespace {
// Journal record tags.
constexpr char kStepRecord = 'S';      // a completed lock-step command and every input it used
constexpr char kSampleRecord = 'R';    // real time: one learned sample
constexpr char kStatesRecord = 'T';    // real time: the fleet's latest states
constexpr char kSwitchRecord = 'P';    // real time: the phase switch happened here, from these states
constexpr char kBacklogRecord = 'B';   // lock-step: a sample received during FINISH
constexpr char kEventRecord = 'V';     // a fault the server saw (the report's list)
constexpr char kFitRecord = 'F';       // real time: a zone node's fits (what it learned)
constexpr char kHostRecord = 'H';      // real time: the server took this zone over from its node
}  // namespace

ServerRole::ServerRole(const LakeMap& map, const MissionConfig& mission, ServerRoleConfig config,
                       Journal* journal)
    : map_(&map),
      mission_(mission),
      config_(config),
      journal_(journal),
      server_(map, mission),
      last_states_(mission.vehicles),
      have_state_(mission.vehicles, false),
      state_heard_(mission.vehicles, false) {
  auto problems = config_.protocol.validate();
  if (!problems.empty()) throw std::invalid_argument("protocol: " + join_problems(problems));
  for (int v = 0; v < mission_.vehicles; ++v) peers_[{RoleKind::kVehicle, v}] = Peer{};
  if (mission_.federated())
    for (int k = 0; k < mission_.vehicles; ++k) peers_[{RoleKind::kNode, k}] = Peer{};
  result_.tracks.resize(mission_.vehicles);
}

// ---- helpers -------------------------------------------------------------------------------

bool ServerRole::alive(const Address& a) const {
  auto it = peers_.find(a);
  return it != peers_.end() && !it->second.lost;
}

int ServerRole::num_zones() const {
  return server_.phase() == Phase::kExploration ? 0 : server_.zone_plan().zones.size();
}

bool ServerRole::node_expected(int zone) const {
  return mission_.federated() && zone < num_zones() && !hosted_zones_.count(zone) &&
         alive({RoleKind::kNode, zone});
}

// Real time, federated: until zone k's node guides every live vehicle of the zone (their states
// say so; none sent since the plan counts as not yet), the server sends them the guidance the
// node starts from (its zone guidance: the zone's centre, the exploration's uncertainty maximum,
// the sub-swarm's best). A node joining over a slow radio link took 100 s after the plan; its
// zone's vehicles, with their last guidance from before the plan, tripped their failsafe. A node
// declared lost before it guided keeps its stand-in until the server takes the zone over.
bool ServerRole::stands_in_for(int zone) const {
  if (config_.lockstep || !mission_.federated() || zone >= num_zones() || hosted_zones_.count(zone)) return false;
  const std::vector<int>& assignment = server_.zone_plan().assignment;
  for (int v = 0; v < static_cast<int>(assignment.size()); ++v) {
    if (assignment[v] != zone || !alive({RoleKind::kVehicle, v})) continue;
    const VehicleState& s = last_states_[v];
    if (!have_state_[v] || s.zone != zone || s.awaiting_learner) return true;
  }
  return false;
}

int ServerRole::route_of(int vehicle) const {
  const int k = server_.learner_of(vehicle);
  return k >= 0 && hosted_zones_.count(k) ? -1 : k;
}

std::vector<VehicleState> ServerRole::fleet_states() const {
  std::vector<VehicleState> s = last_states_;
  for (int v = 0; v < mission_.vehicles; ++v) {
    s[v].vehicle = v;
    if (lost_vehicles_.count(v)) s[v].done = true;  // a lost vehicle travels no further
  }
  return s;
}

void ServerRole::hear(const Address& from, double now) {
  auto it = peers_.find(from);
  if (it == peers_.end()) return;
  it->second.last_heard = now;
  it->second.settled = true;
  it->second.rejoining = false;
}

// A peer declared lost may be alive behind a slow or healing link (a starved machine answered
// after answer_s): SHUTDOWN is repeated for bye_s to every peer that ever joined, lost or not,
// so the living ones end too instead of waiting out server_gone_s.
bool ServerRole::all_said_bye() const {
  for (const auto& [a, p] : peers_)
    if (p.joined && !pending_.byes.count(a)) return false;
  return true;
}

void ServerRole::done(const std::string& failure) {
  failure_ = failure;
  stage_ = Stage::kDone;
  if (!failure.empty()) log("mission failed: " + failure);
}

// ---- start, joining ------------------------------------------------------------------------

void ServerRole::start(double now, Outbox& out) {
  started_ = now;
  if (journal_) replay();
  if (replayed_) {
    // A restarted server: every peer it knew is given a fresh lease; the Heartbeat with the new
    // boot tells them to say Hello again and to resend what was not acknowledged.
    for (auto& [a, p] : peers_) {
      p.joined = !p.lost;
      p.boot = 0;  // unknown until its Hello
      p.last_heard = now;
      p.settled = false;  // this boot's endpoints are being discovered
      p.rejoining = p.joined;
    }
    fleet_moving_ = true;  // the fleet is under way: no start to wait for
    log("resumed from the journal at command " + std::to_string(cmd_));
    record_event({address(), "resumed from the journal", now, now});
    stage_ = Stage::kRunning;
    running_since_ = now;  // the fleet's answers come over endpoints matched again
    out.send(Heartbeat{address(), config_.boot});
    if (config_.lockstep) issue(step_, now, out);
    next_wake_ = now;
    return;
  }
  out.send(Heartbeat{address(), config_.boot});
  next_wake_ = now + config_.protocol.retry_max_s;
}

void ServerRole::on_hello(const Hello& h, double now, Outbox& out) {
  auto it = peers_.find(h.from);
  if (it == peers_.end()) return;  // not a member of this mission
  Peer& p = it->second;
  const bool restarted = p.joined && p.boot != 0 && p.boot != h.boot;
  const bool back = p.lost;
  // A peer declared lost before it ever joined (a zone node after the join lease) joins late.
  const char* what = back ? (p.joined ? "back" : "joined late") : "restarted";
  if (restarted || back) record_event({h.from, what, p.joined ? p.last_heard : now, now});
  if (restarted || back) log(to_string(h.from) + " " + what + " (boot " + std::to_string(h.boot) + ")");
  p.joined = true;
  if (p.boot != h.boot) p.settled = false;  // a new boot: its endpoints are discovered again
  p.boot = h.boot;
  p.last_heard = now;
  p.rejoining = false;
  if (back) {
    p.lost = false;
    if (h.from.role == RoleKind::kVehicle) lost_vehicles_.erase(h.from.id);
    if (h.from.role == RoleKind::kNode && !hosted_zones_.count(h.from.id)) {
      lost_nodes_.erase(h.from.id);
      node_lost_at_.erase(h.from.id);
    }
  }
  if (stage_ == Stage::kJoining) {
    // The mission starts with the fleet: exploration needs no zone node, and nodes may start
    // only once the plan says which zones exist.
    const bool all = std::all_of(peers_.begin(), peers_.end(), [](const auto& kv) {
      return kv.first.role != RoleKind::kVehicle || kv.second.joined;
    });
    if (all) start_running(now, out);
    return;
  }
  welcome(h.from, out);
}

// A peer declared lost is heard again with the same boot (a partition healed): it is back, and
// its welcome tells it what changed meanwhile (plan, zones the server took over).
void ServerRole::revive(const Address& a, double now, Outbox& out) {
  Peer& p = peers_.at(a);
  record_event({a, "back", p.last_heard, now});
  log(to_string(a) + " is back after " + std::to_string(now - p.last_heard) + " s");
  p.lost = false;
  p.last_heard = now;
  p.back_at = now;
  if (a.role == RoleKind::kVehicle) {
    lost_vehicles_.erase(a.id);
    fleet_changed_ = now;
  }
  if (a.role == RoleKind::kNode && !hosted_zones_.count(a.id)) {
    lost_nodes_.erase(a.id);
    node_lost_at_.erase(a.id);
  }
  welcome(a, out);
}

bool ServerRole::fleet_gone(double now) {
  bool any = false;
  for (const auto& [a, p] : peers_)
    if (a.role == RoleKind::kVehicle && !p.lost) any = true;
  if (any) {
    all_lost_since_ = kNever;
    return false;
  }
  if (all_lost_since_ == kNever) {
    all_lost_since_ = now;
    log("every vehicle is lost: waiting up to " + std::to_string(config_.protocol.server_gone_s) + " s for one to come back");
  }
  return now - all_lost_since_ < config_.protocol.server_gone_s;
}

void ServerRole::welcome(const Address& a, Outbox& out) {
  const Peer& p = peers_.at(a);
  Welcome w;
  w.to = a;
  w.boot = p.boot;
  w.server_boot = config_.boot;
  w.tick = cmd_;
  w.exploiting = server_.phase() != Phase::kExploration;
  w.server_zones.assign(hosted_zones_.begin(), hosted_zones_.end());
  if (a.role == RoleKind::kVehicle && have_state_[a.id]) {
    w.has_state = true;
    w.state = last_states_[a.id];
  }
  out.send(w);
  if (!w.exploiting) return;
  send_plan(out, &a);
  if (config_.lockstep) publish_guidance(cmd_, out);
}

void ServerRole::start_running(double now, Outbox& out) {
  stage_ = Stage::kRunning;
  running_since_ = now;
  int joined = 0;
  for (auto& [a, p] : peers_) {
    if (p.joined) {
      joined += a.role == RoleKind::kVehicle;
      continue;
    }
    if (a.role != RoleKind::kNode) declare_lost(a, p, now);  // a node may join with the plan
  }
  log("mission starts: " + std::to_string(joined) + " of " + std::to_string(mission_.vehicles) + " vehicles");
  for (auto& [a, p] : peers_)
    if (p.joined) welcome(a, out);
  if (config_.lockstep) {
    // The initial states (tick 0) answer the Welcome; repeats re-welcome the missing vehicles.
    pending_ = Pending{};
    pending_.active = true;
    pending_.cmd.tick = 0;
    pending_.cmd.kind = CommandKind::kMove;
    pending_.issued = now;
    pending_.period = config_.protocol.retry_s;
    pending_.next_retry = now + pending_.period;
  }
  next_wake_ = now;
}

// ---- messages ------------------------------------------------------------------------------

void ServerRole::on_message(const Message& m, double now, Outbox& out) {
  if (stage_ == Stage::kDone) return;
  handle(m, now, out);
  // Lock-step moves on as soon as the command in flight has every answer it waits for.
  if (stage_ == Stage::kRunning && pending_.active && (config_.lockstep || pending_.cmd.kind == CommandKind::kFinish) &&
      complete() && !fleet_gone(now))
    finish_step(now, out);
}

void ServerRole::handle(const Message& m, double now, Outbox& out) {
  if (const auto* h = std::get_if<Hello>(&m)) {
    on_hello(*h, now, out);
    return;
  }
  if (const auto* hb = std::get_if<Heartbeat>(&m)) {
    auto it = peers_.find(hb->from);
    if (it == peers_.end() || !it->second.joined) return;
    if (it->second.lost && hb->boot == it->second.boot && stage_ == Stage::kRunning) revive(hb->from, now, out);
    if (!it->second.lost) hear(hb->from, now);
    return;
  }
  if (const auto* b = std::get_if<Bye>(&m)) {
    hear(b->from, now);
    if (stage_ != Stage::kShutdown) return;
    pending_.byes.insert(b->from);
    if (all_said_bye()) stage_ = Stage::kDone;  // everyone said goodbye: no need to wait out bye_s
    return;
  }
  if (const auto* st = std::get_if<VehicleState>(&m)) {
    if (st->vehicle < 0 || st->vehicle >= mission_.vehicles) return;
    const Address a{RoleKind::kVehicle, st->vehicle};
    if (!peers_.at(a).joined || peers_.at(a).lost) return;
    hear(a, now);
    if (pending_.active && pending_.cmd.kind == CommandKind::kFinish) {
      // The answer to FINISH: the vehicle has nothing left unacknowledged.
      if (st->tick == pending_.cmd.tick) pending_.states[st->vehicle] = *st;
      return;
    }
    if (config_.lockstep) {
      if (pending_.active && st->tick == pending_.cmd.tick &&
          (pending_.cmd.kind == CommandKind::kMove || pending_.cmd.kind == CommandKind::kSwitch)) {
        pending_.states[st->vehicle] = *st;
        answered_.insert(a);
        pending_.last = "vehicle state";
        pending_.last_from = a;
      }
    } else if (stage_ == Stage::kRunning) {
      last_states_[st->vehicle] = *st;
      have_state_[st->vehicle] = true;
      state_heard_[st->vehicle] = true;
      const FleetBest best = server_.fleet_best();
      server_.on_state(*st);
      // A new fleet best (the exploration's gbest) is journaled at once: the states record, once
      // a second, may miss the state that carried it, and a restarted server then guided the
      // swarm to a lesser best (the in-memory bus: lake MSE up to 2.3x a clean run).
      const FleetBest& now_best = server_.fleet_best();
      if (!replaying_ && (now_best.valid != best.valid || now_best.value != best.value)) journal_states();
      auto& t = result_.tracks[st->vehicle];
      if (t.empty() || !(t.back() == st->position)) t.push_back(st->position);
      if (st->zone >= 0) plan_acked_.insert(a);
      guidance_dirty_ = true;
    }
    return;
  }
  if (const auto* sm = std::get_if<SampleMsg>(&m)) {
    if (sm->learner != -1) return;
    const int v = sm->sample.vehicle;
    if (v >= 0 && v < mission_.vehicles) hear({RoleKind::kVehicle, v}, now);
    if (config_.lockstep) {
      accept_sample(sm->sample, out);
    } else if (stage_ == Stage::kRunning) {
      realtime_sample(*sm, now, out);
    }
    return;
  }
  if (const auto* fr = std::get_if<FitReportMsg>(&m)) {
    const int k = fr->report.learner;
    if (k < 0 || !mission_.federated() || k >= mission_.vehicles) return;
    const Address a{RoleKind::kNode, k};
    if (!peers_.at(a).joined || peers_.at(a).lost) return;
    hear(a, now);
    if (hosted_zones_.count(k)) return;  // the server learns this zone now
    if (config_.lockstep) {
      if (pending_.active && fr->tick == pending_.cmd.tick && pending_.cmd.kind != CommandKind::kFinish) {
        pending_.reports[k] = fr->report;
        answered_.insert(a);
        pending_.last = "node report";
        pending_.last_from = a;
      }
    } else if (fr->tick == -1) {
      plan_acked_.insert(a);  // real time: the node has the plan and its exploration data
    } else {
      realtime_fit_report(fr->report);
    }
    return;
  }
  if (const auto* zm = std::get_if<ZoneModelMsg>(&m)) {
    const int k = zm->model.zone;
    if (k < 0 || k >= mission_.vehicles || !mission_.federated()) return;
    hear({RoleKind::kNode, k}, now);
    if (pending_.active && pending_.cmd.kind == CommandKind::kFinish && zm->tick == pending_.cmd.tick &&
        !hosted_zones_.count(k)) {
      ZoneModel model = zm->model;
      if (const std::string problem = server_.decode_codes(model); !problem.empty()) {
        log(problem + ": refused");
        return;
      }
      pending_.models[k] = std::move(model);
      pending_.learned[k] = zm->learned;
      pending_.refused[k] = zm->refused;
    }
    return;
  }
  if (const auto* g = std::get_if<GuidanceMsg>(&m)) {
    if (g->learner >= 0 && mission_.federated()) hear({RoleKind::kNode, g->learner}, now);
    return;
  }
}

// A sample for the server (central model, or a zone it hosts). Lock-step keeps it for the
// step it belongs to; it is learned, journaled and acknowledged when the step completes.
bool ServerRole::first_time(const Sample& s, Outbox& out) {
  if (seen_.insert(std::make_tuple(s.vehicle, s.boot, s.seq)).second) return true;
  ++result_.delivery.duplicates;
  if (!replaying_) out.send(SampleAck{-1, s.vehicle, s.boot, {s.seq}});  // the first ack may be lost
  return false;
}

void ServerRole::accept_sample(const Sample& s, Outbox& out) {
  if (!first_time(s, out)) return;
  if (pending_.active && pending_.cmd.kind == CommandKind::kSample && s.tick == pending_.cmd.tick &&
      std::find(pending_.cmd.sample_vehicles.begin(), pending_.cmd.sample_vehicles.end(), s.vehicle) !=
          pending_.cmd.sample_vehicles.end() &&
      !pending_.samples.count(s.vehicle)) {
    pending_.samples[s.vehicle] = s;
    answered_.insert({RoleKind::kVehicle, s.vehicle});
    pending_.last = "vehicle sample";
    pending_.last_from = {RoleKind::kVehicle, s.vehicle};
    return;
  }
  pending_backlog_.push_back(s);
  if (pending_.active && pending_.cmd.kind == CommandKind::kFinish) {
    // The vehicles answer FINISH once everything is acknowledged: journal and acknowledge
    // these now; they are learned when FINISH completes.
    if (journal_ && !replaying_) {
      codec::Writer w;
      w.put(kBacklogRecord);
      w.put(s);
      journal_->append(w.str());
    }
    out.send(SampleAck{-1, s.vehicle, s.boot, {s.seq}});
  }
}

}  // namespace aquafel

namespace aquafel {

// ---- time: leases, repeats ------------------------------------------------------------------

double ServerRole::wake_at() const {
  if (stage_ == Stage::kDone) return kNever;
  return next_wake_;
}

void ServerRole::on_time(double now, Outbox& out) {
  tick_time(now, out);
  next_wake_ = std::max(next_wake_, now + 1e-4);  // never wake in the past (no busy loop)
}

void ServerRole::tick_time(double now, Outbox& out) {
  const ProtocolConfig& pc = config_.protocol;
  next_wake_ = now + pc.heartbeat_s;
  if (stage_ == Stage::kJoining) {
    // The last vehicle is due (fleet - 1) join intervals after the start: its window runs from then.
    if (now - started_ >= pc.join_s + pc.due_s(mission_.vehicles - 1)) {
      const bool any = std::any_of(peers_.begin(), peers_.end(), [](const auto& kv) {
        return kv.first.role == RoleKind::kVehicle && kv.second.joined;
      });
      if (!any) return done("no vehicle joined within " + std::to_string(pc.join_s) + " s");
      start_running(now, out);
    }
    out.send(Heartbeat{address(), config_.boot});
    return;
  }
  check_leases(now, out);
  if (stage_ == Stage::kDone) return;
  // Zone nodes lost for longer than the take-over time: the server learns their zones.
  for (auto it = node_lost_at_.begin(); it != node_lost_at_.end();) {
    if (now - it->second >= pc.node_takeover_s && it->first < num_zones()) {
      host_zone(it->first, now);
      it = node_lost_at_.erase(it);
    } else {
      if (it->first < num_zones()) next_wake_ = std::min(next_wake_, it->second + pc.node_takeover_s);
      ++it;
    }
  }
  if (stage_ == Stage::kShutdown) {
    if (all_said_bye() || now - shutdown_at_ >= pc.bye_s) {
      stage_ = Stage::kDone;
      return;
    }
    if (now >= pending_.next_retry) send_command(now, out);
    next_wake_ = std::min(next_wake_, pending_.next_retry);
    return;
  }
  if (!config_.lockstep) {
    out.send(Heartbeat{address(), config_.boot});
    realtime_time(now, out);
    return;
  }
  if (pending_.active) {
    if (!fleet_gone(now) && complete()) finish_step(now, out);
    // A peer that is heard but does not answer for answer_s is lost all the same (bounded
    // repeats: the step goes on without it). A zone node that has not answered yet has the join
    // lease from the plan to join and answer: it starts with the plan (sixteen secured nodes on
    // two cores took over 15 s), and check_leases ends that wait. A vehicle that has not answered
    // a command yet has the join window (join_s) from the start: it is heard, but its answers'
    // topics may still be matching (secured, at 20 % loss, the first command waited 15 s for
    // one vehicle's state; lost and back at once, it changed the mission: CI, lockstep_loss).
    if (pending_.active && now - pending_.issued > pc.answer_s) {
      for (const Address& a : missing()) {
        if (now - peers_.at(a).back_at <= pc.answer_s) continue;  // came back since: its window
        const bool joining = !answered_.count(a) && (a.role == RoleKind::kNode
                                                         ? now - plan_at_ <= pc.join_lease_s + pc.due_s(a.id)
                                                         : now - running_since_ <= pc.join_s);
        if (!joining) declare_lost(a, peers_.at(a), now);
      }
      // Not with the whole fleet just declared lost: the step would be computed with every
      // vehicle done (a 616k-cell mission's server, slow to answer, ended at command 3); wait
      // for one to come back (fleet_gone), as the lease path does.
      if (!fleet_gone(now) && complete()) finish_step(now, out);
    }
    if (pending_.active && now >= pending_.next_retry) send_command(now, out);
    if (pending_.active) next_wake_ = std::min(next_wake_, pending_.next_retry);
  }
  out.send(Heartbeat{address(), config_.boot});
}

void ServerRole::check_leases(double now, Outbox& out) {
  (void)out;
  if (num_zones() > 0 && plan_at_ < 0) plan_at_ = now;  // also a restarted server's replayed plan
  for (auto& [a, p] : peers_) {
    // The node of a zone that exists and has not joined since the plan: lost after the join lease.
    if (!p.joined && !p.lost && a.role == RoleKind::kNode && a.id < num_zones() && !hosted_zones_.count(a.id) &&
        now - plan_at_ > config_.protocol.join_lease_s + config_.protocol.due_s(a.id))
      declare_lost(a, p, now);
    if (!p.joined || p.lost) continue;
    const ProtocolConfig& pc = config_.protocol;
    const double lease = p.rejoining ? std::max(pc.join_s, pc.join_lease_s) : p.settled ? pc.lease_s : pc.join_lease_s;
    if (now - p.last_heard > lease) declare_lost(a, p, now);
  }
}

void ServerRole::declare_lost(const Address& a, Peer& p, double now) {
  p.lost = true;
  record_event({a, p.joined ? "lost" : "never joined", p.joined ? p.last_heard : started_, now});
  log(to_string(a) + (p.joined ? " lost (silent for " + std::to_string(now - p.last_heard) + " s)" : " never joined"));
  if (a.role == RoleKind::kVehicle) {
    fleet_changed_ = now;
    lost_vehicles_.insert(a.id);
    if (!config_.lockstep && have_state_[a.id]) {
      VehicleState s = last_states_[a.id];
      s.done = true;  // real time: the mission ends without it
      server_.on_state(s);
    }
  } else if (a.role == RoleKind::kNode) {
    lost_nodes_.insert(a.id);
    node_lost_at_[a.id] = now;
    // Lock-step goes on at full speed without the node: waiting for it would only leave its
    // zone unguided, so the server takes the zone over at once. Real time waits node_takeover_s.
    if (config_.lockstep && a.id < num_zones()) {
      host_zone(a.id, now);
      node_lost_at_.erase(a.id);
    }
  }
}

// The documented rule for a zone node that does not come back: the server becomes the zone's
// learner. It starts a zone model from the central data set and the plan, exactly as the node
// did; the zone's vehicles resend every sample they took for the zone to the server.
void ServerRole::host_zone(int zone, double now) {
  if (hosted_zones_.count(zone) || zone >= num_zones()) return;
  auto node = std::make_unique<ZoneNode>(*map_, mission_, zone);
  for (const Sample& s : server_.central_samples()) node->on_exploration_sample(s);
  node->on_plan(server_.zone_plan());
  node->on_states(fleet_states());
  hosted_[zone] = std::move(node);
  hosted_zones_.insert(zone);
  // The lost node's model is gone: its samples count again when the vehicles resend them (as
  // accepted samples and as fits: counted twice, the report had more fits than samples taken).
  const long counted = node_accepted_[zone];
  result_.delivery.accepted -= counted;
  // Its refusals too: the resent samples are screened again here.
  result_.delivery.rejected -= node_refused_[zone];
  node_refused_[zone] = 0;
  if (!config_.lockstep) {  // real time counts a node's fits from its reports' running total
    result_.samples -= static_cast<int>(counted);
    node_fits_ -= static_cast<int>(counted);
  }
  node_accepted_[zone] = 0;
  lost_nodes_.erase(zone);
  // Real time has no step records: a restarted server must learn the zone again, and the
  // journal's later samples of the zone are replayed into it.
  if (journal_ && !replaying_ && !config_.lockstep) {
    codec::Writer w;
    w.put(kHostRecord);
    w.put<std::int32_t>(zone);
    journal_->append(w.str());
  }
  if (!replaying_) {
    record_event({{RoleKind::kNode, zone}, "zone taken over by the server", now, now});
    log("zone " + std::to_string(zone) + ": its node did not come back; the server learns the zone now");
  }
}

// The mission is ending: a lost zone node has no time left to come back.
void ServerRole::take_over_lost_zones(double now) {
  for (auto it = node_lost_at_.begin(); it != node_lost_at_.end();) {
    if (it->first < num_zones()) {
      host_zone(it->first, now);
      it = node_lost_at_.erase(it);
    } else {
      ++it;
    }
  }
}

void ServerRole::learn_hosted(int zone, const Sample& s) {
  auto& node = hosted_.at(zone);
  if (!node->on_sample(s)) {
    ++result_.delivery.rejected;
    result_.rejected_samples++;
  } else {
    ++result_.delivery.accepted;
  }
}

Rejections ServerRole::rejections() const {
  Rejections r = refused_;
  merge_into(r, server_.rejections());
  for (const auto& [k, n] : hosted_) merge_into(r, n->rejections());
  return r;
}

// ---- lock-step ------------------------------------------------------------------------------

void ServerRole::issue(Step step, double now, Outbox& out) {
  pending_ = Pending{};
  pending_.active = true;
  Command& c = pending_.cmd;
  c.tick = ++cmd_;
  switch (step) {
    case Step::kSample:
      c.kind = CommandKind::kSample;
      for (int v : server_.sampling_vehicles())
        if (!lost_vehicles_.count(v)) c.sample_vehicles.push_back(v);
      break;
    case Step::kMove: c.kind = CommandKind::kMove; break;
    case Step::kSwitch:
      c.kind = CommandKind::kSwitch;
      c.count = static_cast<std::int64_t>(server_.central_samples().size());
      break;
    case Step::kFinish:
      c.kind = CommandKind::kFinish;
      c.count = Command::kCollectModels;  // lock-step: the nodes learned every sample in its step
      take_over_lost_zones(now);
      break;
  }
  if (step == Step::kSwitch) {
    record_switch();
    log("phase switch at command " + std::to_string(c.tick) + ": " + std::to_string(num_zones()) + " zones");
  }
  pending_.issued = now;
  pending_.period = config_.protocol.retry_s;
  if (step == Step::kSwitch) plan_tick_ = c.tick;
  if (out_suppressed_) return;  // replay: the command is only rebuilt
  if (step == Step::kSwitch) send_plan(out);
  send_command(now, out);
}

void ServerRole::send_command(double now, Outbox& out) {
  Command& c = pending_.cmd;
  if (pending_.next_retry != kNever && now >= pending_.next_retry) {
    ++c.attempt;
    pending_.period = std::min(pending_.period * 2.0, config_.protocol.retry_max_s);
  }
  c.lost_vehicles.assign(lost_vehicles_.begin(), lost_vehicles_.end());
  c.lost_nodes.assign(lost_nodes_.begin(), lost_nodes_.end());
  c.server_zones.assign(hosted_zones_.begin(), hosted_zones_.end());
  c.awaited_vehicles.clear();
  c.awaited_nodes.clear();
  if (c.attempt > 0) {
    std::set<int> vehicles;
    for (const Address& a : missing()) {
      if (a.role == RoleKind::kVehicle) vehicles.insert(a.id);
      if (a.role != RoleKind::kNode) continue;
      c.awaited_nodes.push_back(a.id);
      const auto& assignment = server_.zone_plan().assignment;  // the node waits for its members
      for (int v = 0; v < static_cast<int>(assignment.size()); ++v)
        if (assignment[v] == a.id) vehicles.insert(v);
    }
    c.awaited_vehicles.assign(vehicles.begin(), vehicles.end());
  }
  if (c.tick == 0) {
    // Start: re-welcome the vehicles whose initial state is missing.
    for (const auto& [a, p] : peers_)
      if (a.role == RoleKind::kVehicle && p.joined && !p.lost && !pending_.states.count(a.id)) welcome(a, out);
  } else {
    if (c.attempt > 0) {
      // Only the awaited vehicles' swarms' guidance again: 32 swarms' guidance to 32 vehicles at
      // every repeat was a thousand encrypted deliveries per repeat (33 processes on 2 cores).
      std::set<int> swarms;
      const auto& assignment = server_.zone_plan().assignment;
      const bool zoned = server_.phase() != Phase::kExploration;
      for (int v : c.awaited_vehicles)
        swarms.insert(zoned && v < static_cast<int>(assignment.size()) ? assignment[v] : -1);
      publish_guidance(c.tick - 1, out, &swarms);
      if (c.kind == CommandKind::kSwitch) {
        // The central data set again only while a node has not answered (on DDS a late node
        // also has it from the writer's history: transient-local).
        bool waiting = false;
        for (int k = 0; k < num_zones(); ++k) waiting |= node_expected(k) && !pending_.reports.count(k);
        send_plan(out, nullptr, waiting);
      }
    }
    out.send(c);
  }
  pending_.next_retry = now + pending_.period;
}

bool ServerRole::complete() const {
  const Command& c = pending_.cmd;
  if (c.tick == 0 || c.kind == CommandKind::kMove || c.kind == CommandKind::kSwitch ||
      c.kind == CommandKind::kFinish) {
    for (int v = 0; v < mission_.vehicles; ++v)
      if (alive({RoleKind::kVehicle, v}) && !pending_.states.count(v)) return false;
    if (c.tick == 0) return true;
  }
  if (c.kind == CommandKind::kSample)
    for (int v : c.sample_vehicles)
      if (alive({RoleKind::kVehicle, v}) && route_of(v) < 0 && !pending_.samples.count(v)) return false;
  if (c.kind == CommandKind::kFinish && c.count != Command::kCollectModels) return true;  // draining
  for (int k = 0; k < num_zones(); ++k) {
    if (!node_expected(k)) continue;
    if (c.kind == CommandKind::kFinish ? !pending_.models.count(k) : !pending_.reports.count(k)) return false;
  }
  return true;
}

std::vector<Address> ServerRole::missing() const {
  std::vector<Address> m;
  if (!pending_.active) return m;
  const Command& c = pending_.cmd;
  if (c.tick == 0 || c.kind == CommandKind::kMove || c.kind == CommandKind::kSwitch || c.kind == CommandKind::kFinish)
    for (int v = 0; v < mission_.vehicles; ++v)
      if (alive({RoleKind::kVehicle, v}) && !pending_.states.count(v)) m.push_back({RoleKind::kVehicle, v});
  if (c.kind == CommandKind::kSample)
    for (int v : c.sample_vehicles)
      if (alive({RoleKind::kVehicle, v}) && route_of(v) < 0 && !pending_.samples.count(v))
        m.push_back({RoleKind::kVehicle, v});
  if (c.kind == CommandKind::kFinish && c.count != Command::kCollectModels) return m;  // draining
  for (int k = 0; k < num_zones(); ++k)
    if (node_expected(k) && (c.kind == CommandKind::kFinish ? !pending_.models.count(k) : !pending_.reports.count(k)))
      m.push_back({RoleKind::kNode, k});
  return m;
}

std::string ServerRole::waiting_for() const {
  if (!pending_.active) return "";
  const Command& c = pending_.cmd;
  std::string w = std::string(to_string(c.kind)) + " " + std::to_string(c.tick) + " attempt " + std::to_string(c.attempt) + ":";
  if (c.tick == 0 || c.kind == CommandKind::kMove || c.kind == CommandKind::kSwitch)
    for (int v = 0; v < mission_.vehicles; ++v)
      if (alive({RoleKind::kVehicle, v}) && !pending_.states.count(v)) w += " state of vehicle/" + std::to_string(v);
  if (c.kind == CommandKind::kSample)
    for (int v : c.sample_vehicles)
      if (alive({RoleKind::kVehicle, v}) && route_of(v) < 0 && !pending_.samples.count(v))
        w += " sample of vehicle/" + std::to_string(v);
  for (int k = 0; k < num_zones(); ++k)
    if (node_expected(k) && (c.kind == CommandKind::kFinish ? !pending_.models.count(k) : !pending_.reports.count(k)))
      w += " answer of node/" + std::to_string(k);
  return w;
}

void ServerRole::finish_step(double now, Outbox& out) {
  const Command c = pending_.cmd;
  if (c.kind == CommandKind::kFinish && c.count != Command::kCollectModels) {
    // Real time: every vehicle's outbox is empty, so every zone node has learned all it will get
    // (a node acknowledges a sample once it learned it). Only now are the models final: one sent
    // before the last samples arrived missed them, and the last fit reports may have been lost.
    begin_finish(now, out, Command::kCollectModels);
    return;
  }
  if (config_.lockstep && !replaying_ && c.tick > 0) {
    step_s_.push_back(now - pending_.issued);
    slowest_step_ = std::max(slowest_step_, {now - pending_.issued, c.tick});
    repeated_steps_ += c.attempt > 0;
    ++last_answer_[*pending_.last ? pending_.last : "other"];
    if (now - pending_.issued > 1.0)
      log("command " + std::to_string(c.tick) + " took " + std::to_string(now - pending_.issued) + " s (" +
          std::to_string(c.attempt) + " repeats); the last answer: " + pending_.last + " of " + to_string(pending_.last_from));
  }
  std::vector<Sample> samples = std::move(pending_backlog_);
  pending_backlog_.clear();
  for (auto& [v, s] : pending_.samples) samples.push_back(s);
  std::vector<VehicleState> states;
  if (c.kind != CommandKind::kFinish)  // FINISH's states only say the vehicles are flushed
    for (auto& [v, s] : pending_.states) states.push_back(s);
  std::map<int, FitReport> reports = pending_.reports;
  if (c.kind == CommandKind::kFinish) {
    for (auto& [k, m] : pending_.models) server_.on_zone_model(m);
    // The nodes' own totals settle what lost fit reports left uncounted (the learned count in
    // real time only: lock-step counts each step's fits; the refused count is a running total
    // in both, so settling it again changes nothing).
    if (!config_.lockstep)
      for (const auto& [k, learned] : pending_.learned) settle_node_count(k, learned);
    for (const auto& [k, refused] : pending_.refused) settle_node_refused(k, refused);
  }
  journal_step(c, samples, reports, states);
  apply_step(c, samples, reports, states);
  // Acknowledge what was learned (it is in the journal now).
  std::map<std::pair<int, std::uint32_t>, std::vector<std::uint64_t>> acks;
  for (const Sample& s : samples) acks[{s.vehicle, s.boot}].push_back(s.seq);
  for (auto& [key, seqs] : acks) out.send(SampleAck{-1, key.first, key.second, seqs});
  pending_.active = false;
  if (c.kind == CommandKind::kFinish) {
    pending_ = Pending{};
    pending_.active = true;
    pending_.cmd.tick = ++cmd_;
    pending_.cmd.kind = CommandKind::kShutdown;
    pending_.period = config_.protocol.retry_max_s / 2;
    stage_ = Stage::kShutdown;
    shutdown_at_ = now;
    send_command(now, out);
    log("mission finished at command " + std::to_string(c.tick));
    return;
  }
  publish_guidance(c.tick, out);
  issue(step_, now, out);
}

std::string ServerRole::step_summary() const {
  if (step_s_.empty()) return "";
  std::vector<double> s = step_s_;
  std::sort(s.begin(), s.end());
  auto ms = [](double x) { return std::to_string(static_cast<int>(std::lround(x * 1e3))); };
  std::string out = std::to_string(s.size()) + " commands answered in " + ms(s[s.size() / 2]) + " ms (median), " +
                    ms(s[s.size() * 9 / 10]) + " ms (90 %), slowest " + std::to_string(slowest_step_.second) + " (" +
                    ms(slowest_step_.first) + " ms), total " + ms(std::accumulate(s.begin(), s.end(), 0.0)) + " ms, " +
                    std::to_string(repeated_steps_) + " repeated; last answer:";
  for (const auto& [what, n] : last_answer_) out += " " + what + " " + std::to_string(n);
  return out;
}

void ServerRole::apply_step(const Command& c, const std::vector<Sample>& samples,
                            const std::map<int, FitReport>& reports,
                            const std::vector<VehicleState>& in_states) {
  for (const Sample& s : samples) {
    const int k = server_.learner_of(s.vehicle);
    if (k >= 0 && hosted_zones_.count(k)) {
      learn_hosted(k, s);
    } else if (server_.on_sample(s)) {
      ++result_.delivery.accepted;
    } else {
      ++result_.delivery.rejected;
      log("sample rejected: " + server_.last_rejection());
    }
    seen_.insert(std::make_tuple(s.vehicle, s.boot, s.seq));
  }
  for (const VehicleState& s : in_states) {
    last_states_[s.vehicle] = s;
    have_state_[s.vehicle] = true;
  }
  const std::vector<VehicleState> states = fleet_states();
  server_.set_lost(lost_vehicles_);  // as the command had them (replayed from the journal too)
  auto record_tracks = [&]() {
    for (const auto& s : in_states) {
      auto& t = result_.tracks[s.vehicle];
      if (t.empty() || !(t.back() == s.position)) t.push_back(s.position);
    }
  };
  if (c.tick == 0) {
    record_tracks();
    step_ = server_.start(states);
    return;
  }
  switch (c.kind) {
    case CommandKind::kSample: {
      result_.samples += static_cast<int>(c.sample_vehicles.size());
      for (int k = 0; k < num_zones(); ++k) {
        FitReport r;
        if (hosted_zones_.count(k)) {
          r = hosted_.at(k)->end_sampling_event();
        } else {
          auto it = reports.find(k);
          if (it == reports.end()) continue;
          r = it->second;
          result_.delivery.accepted += r.fits;  // learned by the zone node
          node_accepted_[k] += r.fits;
          settle_node_refused(k, r.refused);
        }
        node_fits_ += r.fits;
        server_.on_fit_report(r);
      }
      step_ = server_.after_sampling();
      break;
    }
    case CommandKind::kMove: {
      for (auto& [k, n] : hosted_) n->on_states(states);
      record_tracks();
      ++result_.iterations;
      step_ = server_.after_move(states);
      if (on_iteration && !replaying_) on_iteration(states);
      break;
    }
    case CommandKind::kSwitch:
      for (auto& [k, n] : hosted_) n->on_states(states);
      server_.on_vehicle_states(states);
      step_ = Step::kMove;
      break;
    case CommandKind::kFinish: {
      for (auto& [k, n] : hosted_) server_.on_zone_model(n->model(mission_.zone_models_whole_lake));
      {
        std::vector<std::vector<double>> mean, sd;
        server_.final_maps(mean, sd);
        result_.mean = std::move(mean[0]);
        result_.stddev = std::move(sd[0]);
        result_.extra_mean.assign(std::make_move_iterator(mean.begin() + 1), std::make_move_iterator(mean.end()));
        result_.extra_stddev.assign(std::make_move_iterator(sd.begin() + 1), std::make_move_iterator(sd.end()));
      }
      result_.plan = server_.zone_plan();
      result_.distances = server_.distances();
      result_.fits = server_.central().num_fits() + node_fits_;
      for (auto& [k, n] : hosted_) result_.fits += n->num_fits();
      {
        std::vector<const Learner*> learners{&server_.central()};
        for (auto& [k, n] : hosted_) learners.push_back(n->learner());
        result_.model = model_stats(*map_, learners);
      }
      result_.rejected_samples = server_.rejected_samples();
      for (auto& [k, n] : hosted_) result_.rejected_samples += n->rejected_samples();
      for (const auto& [k, n] : node_refused_) result_.rejected_samples += static_cast<int>(n);
      result_.rejections = rejections();
      result_.drift = server_.central().drift();
      result_.drift_gain = server_.central().drift_gain();
      result_.zone_drifts = server_.zone_drifts();
      result_.current_evidence = server_.current_evidence();
      result_.map_clock = server_.central().clock();
      step_ = Step::kFinish;
      break;
    }
    case CommandKind::kShutdown: break;
  }
}

void ServerRole::publish_guidance(std::int64_t stamp, Outbox& out, const std::set<int>* swarms) {
  for (const Guidance& g : server_.guidance()) {
    // After the switch the server leads the zones (centralized) and, while a vehicle is spare,
    // the fleet's exploration swarm.
    const bool fleet = g.swarm < 0;
    if (server_.phase() != Phase::kExploration && fleet && !server_.has_spare_vehicles()) continue;
    if (swarms && !swarms->count(g.swarm)) continue;
    if (server_.phase() != Phase::kExploration && !fleet && mission_.federated()) {
      const bool interim = stands_in_for(g.swarm);
      if (interim) out.send(GuidanceMsg{stamp, g, -1, config_.boot, true});
      if (interim != (standing_in_.count(g.swarm) > 0)) {
        if (interim) standing_in_.insert(g.swarm);
        else standing_in_.erase(g.swarm);
        if (!hosted_zones_.count(g.swarm))  // else host_zone() said the server learns it now
          log("zone " + std::to_string(g.swarm) +
              (interim ? ": the server guides its vehicles until its node does" : ": its node guides its vehicles"));
      }
      continue;
    }
    out.send(GuidanceMsg{stamp, g, -1, config_.boot});
  }
  for (auto& [k, n] : hosted_)
    if (!swarms || swarms->count(k)) out.send(GuidanceMsg{stamp, n->guidance(), -1, config_.boot});
}

void ServerRole::send_plan(Outbox& out, const Address* only, bool with_data) {
  const std::int64_t tick = plan_tick_;
  if (!only || only->role == RoleKind::kVehicle || only->role == RoleKind::kNode)
    out.send(PlanMsg{tick, server_.zone_plan()});
  if (!mission_.federated() || !with_data) return;
  if (only) {
    if (only->role == RoleKind::kNode && only->id < num_zones() && !hosted_zones_.count(only->id))
      out.send(ExplorationData{only->id, tick, server_.central_samples()});
    return;
  }
  // One message for every node, not one per zone: the topic is fragmented, so it has no content
  // filter (Fast DDS 2.9), and every node would receive every zone's copy (16 ASVs: 16 x 16).
  bool any = false;
  for (int k = 0; k < num_zones(); ++k) any |= !hosted_zones_.count(k);
  if (any) out.send(ExplorationData{ExplorationData::kEveryZone, tick, server_.central_samples()});
}

void ServerRole::on_busy(double seconds) {
  // Every wait for peers moves on by the time this server computed: what they sent meanwhile is
  // queued, not missing (a 616k-cell lock-step mission: 32 one-sample fits took 18 s in one step
  // and the answer deadline declared the whole fleet lost). Retries are not waits for peers.
  auto move = [seconds](double& t) {
    if (t > -kNever / 2 && t < kNever / 2) t += seconds;
  };
  for (auto& [a, p] : peers_) {
    move(p.last_heard);
    move(p.back_at);
  }
  if (pending_.active) move(pending_.issued);
  move(started_);
  move(running_since_);
  if (plan_at_ >= 0) move(plan_at_);
  for (auto& [zone, at] : node_lost_at_) move(at);
  move(all_lost_since_);
  move(fleet_changed_);
  move(switch_due_);
}

void ServerRole::stop(double now, Outbox& out) {
  (void)now;
  out.send(Bye{address(), config_.boot});
  // Not a failure: the journal keeps the mission for a restart.
  if (stage_ != Stage::kDone) {
    log(result_.mean.empty() ? "stopped before the mission ended" : "stopped");
    stage_ = Stage::kDone;
  }
}

}  // namespace aquafel

namespace aquafel {

// ---- real time ------------------------------------------------------------------------------

void ServerRole::realtime_sample(const SampleMsg& m, double now, Outbox& out) {
  (void)now;
  const Sample& s = m.sample;
  if (!first_time(s, out)) return;
  const int k = server_.learner_of(s.vehicle);
  double ls = 0.0;
  bool ok = true;
  if (k >= 0 && hosted_zones_.count(k)) {
    auto& node = hosted_.at(k);
    ok = node->on_sample(s);
    const FitReport r = node->end_sampling_event();
    if (!r.length_scales.empty()) ls = r.length_scales.back();
    result_.fits += r.fits;
  } else {
    ok = server_.on_sample(s);
    ls = server_.central().length_scale();
  }
  if (!ok) {
    ++result_.delivery.rejected;
    ++result_.rejected_samples;
    log("sample rejected: " + (k >= 0 && hosted_zones_.count(k) ? hosted_.at(k)->last_rejection() : server_.last_rejection()));
  } else {
    ++result_.delivery.accepted;
  }
  if (journal_ && !replaying_) {
    codec::Writer w;
    w.put(kSampleRecord);
    w.put(s);
    journal_->append(w.str());
  }
  if (replaying_) return;
  out.send(SampleAck{-1, s.vehicle, s.boot, {s.seq}});
  if (!ok) return;
  ++result_.samples;
  FitReport r;
  r.learner = -1;
  r.vehicles = {s.vehicle};
  r.length_scales = {ls};
  r.fits = 1;
  out.send(FitReportMsg{stamp(), r});
  server_.refresh_guidance();
  guidance_dirty_ = true;
}

// A zone node learned these samples: journaled, so a restarted server still counts them (the
// node keeps the samples; the server only counts and uses the length-scales).
void ServerRole::realtime_fit_report(const FitReport& r) {
  if (journal_ && !replaying_) {
    codec::Writer w;
    w.put(kFitRecord);
    w.put(r);
    journal_->append(w.str());
  }
  server_.on_fit_report(r);
  // Counted from the node's running total: reports sent while the server was down are lost,
  // the node's count is not.
  if (r.total > 0) {
    settle_node_count(r.learner, r.total);
  } else {
    count_node_fits(r.learner, r.fits);
  }
  settle_node_refused(r.learner, r.refused);
}

void ServerRole::settle_node_refused(int zone, std::int64_t refused) {
  if (zone < 0 || hosted_zones_.count(zone)) return;
  const long fresh = std::max<long>(0, static_cast<long>(refused) - node_refused_[zone]);
  result_.delivery.rejected += fresh;
  node_refused_[zone] += fresh;
}

void ServerRole::settle_node_count(int zone, std::int64_t total) {
  count_node_fits(zone, std::max<long>(0, static_cast<long>(total) - node_accepted_[zone]));
}

void ServerRole::count_node_fits(int zone, long fresh) {
  node_fits_ += static_cast<int>(fresh);
  result_.samples += static_cast<int>(fresh);
  result_.delivery.accepted += fresh;
  node_accepted_[zone] += fresh;
}

void ServerRole::begin_finish(double now, Outbox& out, std::int64_t what) {
  take_over_lost_zones(now);
  pending_ = Pending{};
  pending_.active = true;
  pending_.cmd.tick = stamp();
  pending_.cmd.kind = CommandKind::kFinish;
  pending_.cmd.count = what;
  pending_.issued = now;
  pending_.period = config_.protocol.retry_s;
  log(what == Command::kCollectModels ? "every outbox is empty: collecting the zone models"
                                      : "every vehicle reached its budget (or is lost): waiting for their outboxes to empty");
  send_command(now, out);
}

// The switch computes the zones from the exploration samples, so it waits (at most answer_s)
// until no live vehicle has one in flight: at 20 % loss, or after a restart, samples wait in the
// vehicles' outboxes for a resend, and a switch without them left a true peak without a zone
// (CI, realtime_loss: 3 zones from 70 samples of 88, MSE lake 0.0072; a restarted server that
// switched before the fleet had resent: 0.0049). The fleet explores on meanwhile.
bool ServerRole::exploration_drained(double now) {
  if (switch_due_ == kNever) switch_due_ = now;
  int waiting = 0;
  for (const auto& [a, p] : peers_)
    if (a.role == RoleKind::kVehicle && p.joined && !p.lost && (!state_heard_[a.id] || last_states_[a.id].unacked > 0))
      ++waiting;
  if (waiting == 0) return true;
  if (now - switch_due_ < config_.protocol.answer_s) return false;
  log("phase switch with " + std::to_string(waiting) + " vehicle(s) still holding exploration samples after " +
      std::to_string(config_.protocol.answer_s) + " s");
  return true;
}

void ServerRole::realtime_time(double now, Outbox& out) {
  const ProtocolConfig& pc = config_.protocol;
  if (pending_.active) {  // FINISH in flight
    if (complete()) {
      finish_step(now, out);
      return;
    }
    if (now >= pending_.next_retry) send_command(now, out);
    next_wake_ = std::min(next_wake_, pending_.next_retry);
    return;
  }
  if (server_.exploration_over() && exploration_drained(now)) {
    server_.begin_exploitation();
    plan_tick_ = stamp();
    record_switch();
    if (journal_) {
      // With the states the plan's assignment came from: the last states record may be up to a
      // second older (at time scale 400, 8 cells), and a restarted server that assigned the
      // zones from those would guide vehicles to other zones than the plan they have.
      codec::Writer w;
      w.put(kSwitchRecord);
      w.put(plan_tick_);
      put_known_states(w);
      journal_->append(w.str());
    }
    log("phase switch: " + std::to_string(num_zones()) + " zones from " +
        std::to_string(server_.central().num_samples()) + " exploration samples");
    send_plan(out);
    plan_resend_ = now + pc.retry_max_s;
    guidance_dirty_ = true;
  }
  if (num_zones() > 0 && now >= plan_resend_) {
    bool all = true;
    for (const auto& [a, p] : peers_) {
      if (!p.joined || p.lost || plan_acked_.count(a)) continue;
      if (a.role == RoleKind::kNode && (a.id >= num_zones() || hosted_zones_.count(a.id))) continue;
      all = false;
    }
    if (!all) {
      send_plan(out);
      plan_resend_ = now + pc.retry_max_s;
    } else {
      plan_resend_ = kNever;
    }
  }
  for (auto& [k, n] : hosted_) n->on_states(fleet_states());
  if (!fleet_moving_) {
    // The fleet moves off together: the first guidance waits for every joined vehicle's answer
    // to its welcome (its first state), at most answer_s. At 20 % loss two vehicles' welcomes
    // arrived 9 s late (secured endpoints still matching); the others had explored half their
    // budget meanwhile, and the switch came with 48 exploration samples instead of about 75
    // (CI, realtime_loss: lake MSE 0.0060).
    int waiting = 0;
    for (const auto& [a, p] : peers_)
      if (a.role == RoleKind::kVehicle && p.joined && !p.lost && !state_heard_[a.id]) ++waiting;
    if (waiting > 0 && now - running_since_ < pc.answer_s) {
      next_wake_ = std::min(next_wake_, now + 0.02);
      return;
    }
    if (waiting > 0)
      log("the fleet moves off without " + std::to_string(waiting) + " vehicle(s) that did not answer their welcome in " +
          std::to_string(pc.answer_s) + " s");
    fleet_moving_ = true;
  }
  if ((guidance_dirty_ && now - last_guidance_ >= 0.02) || now - last_guidance_ >= config_.guidance_period_s) {
    publish_guidance(stamp(), out);
    last_guidance_ = now;
    guidance_dirty_ = false;
  }
  if (journal_ && now >= next_states_journal_) {
    journal_states();
    next_states_journal_ = now + 1.0;
  }
  // A vehicle lost or back in the last answer_s may be one of several behind a healing
  // partition: give the others time to be heard before ending without them.
  if (server_.all_done() && !fleet_gone(now) && now - fleet_changed_ >= pc.answer_s) {
    begin_finish(now, out, 0);
    return;
  }
  next_wake_ = std::min({next_wake_, last_guidance_ + (guidance_dirty_ ? 0.02 : config_.guidance_period_s),
                         plan_resend_});
}

// ---- journal --------------------------------------------------------------------------------

void ServerRole::record_event(const PeerEvent& e) {
  result_.events.push_back(e);
  if (!journal_ || replaying_) return;
  codec::Writer w;
  w.put(kEventRecord);
  w.put<std::int32_t>(static_cast<std::int32_t>(e.peer.role));
  w.put<std::int32_t>(e.peer.id);
  w.put<std::uint64_t>(e.what.size());
  for (char ch : e.what) w.put(ch);
  w.put(e.last_heard);
  w.put(e.detected);
  journal_->append(w.str());
}

void ServerRole::journal_step(const Command& c, const std::vector<Sample>& samples,
                              const std::map<int, FitReport>& reports,
                              const std::vector<VehicleState>& states) {
  if (!journal_ || replaying_ || !config_.lockstep || c.kind == CommandKind::kFinish) return;
  codec::Writer w;
  w.put(kStepRecord);
  w.put(c.tick);
  w.put<std::int32_t>(static_cast<std::int32_t>(c.kind));
  w.put_vector(c.sample_vehicles);
  w.put<std::uint64_t>(samples.size());
  for (const auto& s : samples) w.put(s);
  w.put<std::uint64_t>(reports.size());
  for (const auto& [k, r] : reports) w.put(r);
  w.put<std::uint64_t>(states.size());
  for (const auto& s : states) w.put(s);
  w.put_vector(std::vector<int>(hosted_zones_.begin(), hosted_zones_.end()));
  w.put_vector(std::vector<int>(lost_vehicles_.begin(), lost_vehicles_.end()));
  journal_->append(w.str());
}

void ServerRole::record_switch() {
  result_.exploration_mean = server_.central().mean_on_lake();
  result_.switch_samples = server_.num_switch_samples();
  result_.switch_distances.clear();
  for (const auto& st : last_states_) result_.switch_distances.push_back(st.distance);
}

void ServerRole::put_known_states(codec::Writer& w) const {
  std::vector<VehicleState> known;
  for (int v = 0; v < mission_.vehicles; ++v)
    if (have_state_[v]) known.push_back(last_states_[v]);
  w.put<std::uint64_t>(known.size());
  for (const auto& s : known) w.put(s);
}

void ServerRole::journal_states() {
  if (!journal_) return;
  codec::Writer w;
  w.put(kStatesRecord);
  put_known_states(w);
  journal_->append(w.str());
}

void ServerRole::replay_known_states(codec::Reader& r) {
  const auto n = r.get<std::uint64_t>("states");
  for (std::uint64_t i = 0; i < n; ++i) {
    const VehicleState s = r.state();
    if (s.vehicle < 0 || s.vehicle >= mission_.vehicles)
      throw std::runtime_error("journal: a state of vehicle " + std::to_string(s.vehicle) + " in a fleet of " +
                               std::to_string(mission_.vehicles));
    last_states_[s.vehicle] = s;
    have_state_[s.vehicle] = true;
    server_.on_state(s);
  }
}

void ServerRole::replay() {
  const std::vector<std::string> records = journal_->records();
  if (records.empty()) return;
  replaying_ = true;
  out_suppressed_ = true;
  Outbox sink;
  for (const std::string& rec : records) {
    codec::Reader r(rec);
    const char tag = r.get<char>("tag");
    if (tag == kStepRecord) {
      Command c;
      c.tick = r.get<std::int64_t>("tick");
      c.kind = static_cast<CommandKind>(r.get<std::int32_t>("kind"));
      c.sample_vehicles = r.get_vector<int>("sample_vehicles");
      std::vector<Sample> samples(r.get<std::uint64_t>("samples"));
      for (auto& s : samples) s = r.sample();
      std::map<int, FitReport> reports;
      const auto nr = r.get<std::uint64_t>("reports");
      for (std::uint64_t i = 0; i < nr; ++i) {
        FitReport fr = r.report();
        reports[fr.learner] = fr;
      }
      std::vector<VehicleState> states(r.get<std::uint64_t>("states"));
      for (auto& s : states) s = r.state();
      const auto hosted = r.get_vector<int>("hosted");
      const auto lost = r.get_vector<int>("lost");
      if (c.tick != 0) {
        issue(step_, 0.0, sink);
        if (pending_.cmd.tick != c.tick || pending_.cmd.kind != c.kind)
          throw std::runtime_error("journal: command " + std::to_string(c.tick) +
                                   " does not match this mission (another scenario's journal?)");
      }
      cmd_ = c.tick;
      for (int k : hosted) host_zone(k, 0.0);
      lost_vehicles_ = std::set<int>(lost.begin(), lost.end());
      apply_step(c, samples, reports, states);
    } else if (tag == kSampleRecord) {
      realtime_sample(SampleMsg{-1, r.sample()}, 0.0, sink);
    } else if (tag == kFitRecord) {
      realtime_fit_report(r.report());
    } else if (tag == kStatesRecord) {
      replay_known_states(r);
    } else if (tag == kBacklogRecord) {
      const Sample smp = r.sample();
      seen_.insert(std::make_tuple(smp.vehicle, smp.boot, smp.seq));
      pending_backlog_.push_back(smp);
    } else if (tag == kEventRecord) {
      PeerEvent e;
      e.peer.role = static_cast<RoleKind>(r.get<std::int32_t>("event role"));
      e.peer.id = r.get<std::int32_t>("event id");
      const auto chars = r.get_vector<char>("event text");
      e.what.assign(chars.begin(), chars.end());
      e.last_heard = r.get<double>("last heard");
      e.detected = r.get<double>("detected");
      result_.events.push_back(e);
    } else if (tag == kSwitchRecord) {
      plan_tick_ = r.get<std::int64_t>("plan tick");
      replay_known_states(r);  // the plan's assignment comes from them
      server_.begin_exploitation();
      record_switch();  // the result of a restarted server says what the switch had
    } else if (tag == kHostRecord) {
      host_zone(r.get<std::int32_t>("hosted zone"), 0.0);
    }
  }
  for (int v : lost_vehicles_) peers_[{RoleKind::kVehicle, v}].lost = true;
  pending_ = Pending{};
  replaying_ = false;
  out_suppressed_ = false;
  replayed_ = true;
}

}  // namespace aquafel
