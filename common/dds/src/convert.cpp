#include "aquafel/dds/convert.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "aquafel/core/server.hpp"

namespace aquafel::dds {
namespace {

[[noreturn]] void bad(const std::string& what) {
  throw std::invalid_argument("malformed message: " + what);
}

aquafel_idl::Point to_point(Vec2 v) {
  aquafel_idl::Point p;
  p.x(v.x);
  p.y(v.y);
  return p;
}
Vec2 from_point(const aquafel_idl::Point& p) { return {p.x(), p.y()}; }

std::vector<std::int32_t> to_i32(const std::vector<int>& v) { return {v.begin(), v.end()}; }
std::vector<int> from_i32(const std::vector<std::int32_t>& v) { return {v.begin(), v.end()}; }

float narrow(double v) {
  if (std::isnan(v)) return std::numeric_limits<float>::quiet_NaN();
  if (v > std::numeric_limits<float>::max()) return std::numeric_limits<float>::infinity();
  if (v < -std::numeric_limits<float>::max()) return -std::numeric_limits<float>::infinity();
  return static_cast<float>(v);
}

}  // namespace

// ---- commands, status --------------------------------------------------------------------

void add_traffic_counters(const TrafficReport& report, RoleStatus& status) {
  for (const auto& [topic, e] : report.topics) {
    status.counters.emplace_back(topic + "/tx_messages", static_cast<std::int64_t>(e.sent_messages));
    status.counters.emplace_back(topic + "/tx_bytes", static_cast<std::int64_t>(e.sent_bytes));
    status.counters.emplace_back(topic + "/rx_messages", static_cast<std::int64_t>(e.received_messages));
    status.counters.emplace_back(topic + "/rx_bytes", static_cast<std::int64_t>(e.received_bytes));
  }
}

TrafficReport traffic_from_counters(const RoleStatus& status) {
  TrafficReport r;
  const std::pair<const char*, std::uint64_t TrafficEntry::*> fields[] = {
      {"/tx_messages", &TrafficEntry::sent_messages},
      {"/tx_bytes", &TrafficEntry::sent_bytes},
      {"/rx_messages", &TrafficEntry::received_messages},
      {"/rx_bytes", &TrafficEntry::received_bytes},
  };
  for (const auto& [name, value] : status.counters) {
    for (const auto& [suffix, member] : fields) {
      const std::string s(suffix);
      if (name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0) {
        r.topics[name.substr(0, name.size() - s.size())].*member = static_cast<std::uint64_t>(value);
        break;
      }
    }
  }
  return r;
}

// ---- vehicle state, sample ------------------------------------------------------------------

aquafel_idl::VehicleState to_idl(const VehicleState& s) {
  aquafel_idl::VehicleState o;
  o.vehicle(s.vehicle);
  o.tick(s.tick);
  o.x(s.position.x);
  o.y(s.position.y);
  o.vx(s.velocity.x);
  o.vy(s.velocity.y);
  o.reading(s.reading);
  o.distance(s.distance);
  o.pbest_x(s.pbest.x);
  o.pbest_y(s.pbest.y);
  o.pbest_value(s.pbest_value);
  o.done(s.done);
  o.zone(s.zone);
  return o;
}

VehicleState from_idl(const aquafel_idl::VehicleState& s) {
  VehicleState o;
  o.vehicle = s.vehicle();
  o.tick = s.tick();
  o.position = {s.x(), s.y()};
  o.velocity = {s.vx(), s.vy()};
  o.reading = s.reading();
  o.distance = s.distance();
  o.pbest = {s.pbest_x(), s.pbest_y()};
  o.pbest_value = s.pbest_value();
  o.done = s.done();
  o.zone = s.zone();
  return o;
}

aquafel_idl::Sample to_idl(const Sample& s, int learner) {
  aquafel_idl::Sample o;
  o.vehicle(s.vehicle);
  o.boot(s.boot);
  o.seq(s.seq);
  o.tick(s.tick);
  o.x(s.position.x);
  o.y(s.position.y);
  o.value(s.value);
  o.learner(learner);
  return o;
}

Sample from_idl(const aquafel_idl::Sample& s) {
  Sample o;
  o.vehicle = s.vehicle();
  o.boot = s.boot();
  o.seq = s.seq();
  o.tick = s.tick();
  o.position = {s.x(), s.y()};
  o.value = s.value();
  return o;
}

// ---- guidance, fit report ---------------------------------------------------------------------

aquafel_idl::Guidance to_idl(const Guidance& g, std::int64_t tick) {
  aquafel_idl::Guidance o;
  o.swarm(g.swarm);
  o.version(g.version);
  o.tick(tick);
  o.c1(g.coeff.c1);
  o.c2(g.coeff.c2);
  o.c3(g.coeff.c3);
  o.c4(g.coeff.c4);
  o.inertia(g.inertia);
  o.gbest(to_point(g.gbest));
  o.max_uncertainty(to_point(g.max_uncertainty));
  o.max_mean(to_point(g.max_mean));
  o.uncertainty_targets().reserve(g.uncertainty_targets.size());
  for (Vec2 t : g.uncertainty_targets) o.uncertainty_targets().push_back(to_point(t));
  return o;
}

Guidance from_idl(const aquafel_idl::Guidance& g) {
  Guidance o;
  o.swarm = g.swarm();
  o.version = g.version();
  o.coeff = {g.c1(), g.c2(), g.c3(), g.c4()};
  o.inertia = g.inertia();
  o.gbest = from_point(g.gbest());
  o.max_uncertainty = from_point(g.max_uncertainty());
  o.max_mean = from_point(g.max_mean());
  o.uncertainty_targets.reserve(g.uncertainty_targets().size());
  for (const auto& p : g.uncertainty_targets()) o.uncertainty_targets.push_back(from_point(p));
  return o;
}

aquafel_idl::FitReport to_idl(const FitReport& r, std::int64_t tick) {
  aquafel_idl::FitReport o;
  o.learner(r.learner);
  o.tick(tick);
  o.vehicles(to_i32(r.vehicles));
  o.length_scales(r.length_scales);
  o.fits(r.fits);
  o.total(r.total);
  return o;
}

FitReport from_idl(const aquafel_idl::FitReport& r) {
  if (r.vehicles().size() != r.length_scales().size()) {
    bad("FitReport: " + std::to_string(r.vehicles().size()) + " vehicles but " +
        std::to_string(r.length_scales().size()) + " length_scales");
  }
  FitReport o;
  o.learner = r.learner();
  o.vehicles = from_i32(r.vehicles());
  o.length_scales = r.length_scales();
  o.fits = r.fits();
  o.total = r.total();
  return o;
}

// ---- zone plan ------------------------------------------------------------------------------

aquafel_idl::ZonePlan to_idl(const ZonePlan& p, std::int64_t tick) {
  const ActionZones& z = p.zones;
  aquafel_idl::ZonePlan o;
  o.tick(tick);
  o.radius(z.radius);
  o.centre(to_i32(z.centre));
  o.peak(z.peak);
  o.priority(z.priority);
  o.assignment(to_i32(p.assignment));
  o.global_max_uncertainty_x(p.global_max_uncertainty.x);
  o.global_max_uncertainty_y(p.global_max_uncertainty.y);
  return o;
}

// Without its cells: the receiving role completes it against its map (complete_zone_plan).
ZonePlan from_idl(const aquafel_idl::ZonePlan& p) {
  const std::size_t zones = p.centre().size();
  if (p.peak().size() != zones || p.priority().size() != zones) {
    bad("ZonePlan: centre/peak/priority sizes differ (" + std::to_string(zones) + " centres)");
  }
  for (std::int32_t z : p.assignment()) {
    if (z < -1 || z >= static_cast<std::int32_t>(zones)) bad("ZonePlan: assignment holds " + std::to_string(z));
  }
  ZonePlan o;
  ActionZones& z = o.zones;
  z.radius = p.radius();
  z.centre = from_i32(p.centre());
  z.peak = p.peak();
  z.priority = p.priority();
  o.assignment = from_i32(p.assignment());
  o.global_max_uncertainty = {p.global_max_uncertainty_x(), p.global_max_uncertainty_y()};
  return o;
}

// ---- model grid -----------------------------------------------------------------------------

std::vector<std::int32_t> encode_runs(const std::vector<int>& indices) {
  std::vector<std::int32_t> runs;
  std::size_t i = 0;
  while (i < indices.size()) {
    std::size_t j = i + 1;
    while (j < indices.size() && static_cast<long long>(indices[j]) == static_cast<long long>(indices[j - 1]) + 1) ++j;
    runs.push_back(indices[i]);
    runs.push_back(static_cast<std::int32_t>(j - i));
    i = j;
  }
  return runs;
}

std::vector<int> decode_runs(const std::vector<std::int32_t>& runs, long long expected_count) {
  if (runs.size() % 2 != 0) bad("cell_runs has an odd length");
  long long total = 0;
  for (std::size_t i = 1; i < runs.size(); i += 2) {
    if (runs[i] < 0) bad("cell_runs has a negative count");
    total += runs[i];
  }
  if (expected_count >= 0 && total != expected_count) {
    bad("cell_runs describe " + std::to_string(total) + " cells, cell_count says " +
        std::to_string(expected_count));
  }
  std::vector<int> cells;
  cells.reserve(static_cast<std::size_t>(total));
  for (std::size_t i = 0; i < runs.size(); i += 2) {
    const long long first = runs[i];
    if (first + runs[i + 1] - 1 > std::numeric_limits<int>::max()) bad("cell_runs overflow");
    for (std::int32_t k = 0; k < runs[i + 1]; ++k) cells.push_back(static_cast<int>(first + k));
  }
  return cells;
}

aquafel_idl::ModelGrid to_idl(const ZoneModel& m, ModelEncoding encoding, std::uint64_t version,
                              std::int64_t tick) {
  if (m.mean.size() != m.cells.size() || m.stddev.size() != m.cells.size()) {
    throw std::invalid_argument("to_idl(ZoneModel): cells, mean and stddev sizes differ");
  }
  aquafel_idl::ModelGrid o;
  o.zone(m.zone);
  o.version(version);
  o.tick(tick);
  o.cell_count(static_cast<std::int32_t>(m.cells.size()));
  o.cell_runs(encode_runs(m.cells));
  if (encoding == ModelEncoding::kFloat32) {
    o.encoding(aquafel_idl::FLOAT32_MEAN_STD);
    o.mean32().reserve(m.mean.size());
    o.std32().reserve(m.stddev.size());
    for (double v : m.mean) o.mean32().push_back(narrow(v));
    for (double v : m.stddev) o.std32().push_back(narrow(v));
  } else {
    o.encoding(aquafel_idl::FLOAT64_MEAN_STD);
    o.mean64(m.mean);
    o.std64(m.stddev);
  }
  return o;
}

ModelEncoding encoding_of(const aquafel_idl::ModelGrid& m) {
  switch (m.encoding()) {
    case aquafel_idl::FLOAT32_MEAN_STD: return ModelEncoding::kFloat32;
    case aquafel_idl::FLOAT64_MEAN_STD: return ModelEncoding::kFloat64;
  }
  bad("ModelGrid: unknown encoding " + std::to_string(static_cast<unsigned>(m.encoding())));
}

ZoneModel from_idl(const aquafel_idl::ModelGrid& m) {
  if (m.cell_count() < 0) bad("ModelGrid: negative cell_count");
  ZoneModel o;
  o.zone = m.zone();
  o.cells = decode_runs(m.cell_runs(), m.cell_count());
  const std::size_t n = o.cells.size();
  if (encoding_of(m) == ModelEncoding::kFloat32) {
    if (m.mean32().size() != n || m.std32().size() != n || !m.mean64().empty() || !m.std64().empty()) {
      bad("ModelGrid: FLOAT32_MEAN_STD needs mean32/std32 of " + std::to_string(n) +
          " values and empty mean64/std64");
    }
    o.mean.assign(m.mean32().begin(), m.mean32().end());
    o.stddev.assign(m.std32().begin(), m.std32().end());
  } else {
    if (m.mean64().size() != n || m.std64().size() != n || !m.mean32().empty() || !m.std32().empty()) {
      bad("ModelGrid: FLOAT64_MEAN_STD needs mean64/std64 of " + std::to_string(n) +
          " values and empty mean32/std32");
    }
    o.mean = m.mean64();
    o.stddev = m.std64();
  }
  return o;
}

// ---- command, mission, status -----------------------------------------------------------------

aquafel_idl::Command to_idl(const Command& c) {
  aquafel_idl::Command o;
  o.tick(c.tick);
  switch (c.kind) {
    case CommandKind::kMove: o.kind(aquafel_idl::COMMAND_MOVE); break;
    case CommandKind::kSample: o.kind(aquafel_idl::COMMAND_SAMPLE); break;
    case CommandKind::kSwitch: o.kind(aquafel_idl::COMMAND_SWITCH); break;
    case CommandKind::kFinish: o.kind(aquafel_idl::COMMAND_FINISH); break;
    case CommandKind::kShutdown: o.kind(aquafel_idl::COMMAND_SHUTDOWN); break;
  }
  o.sample_vehicles(to_i32(c.sample_vehicles));
  o.count(c.count);
  o.attempt(c.attempt);
  o.lost_vehicles(to_i32(c.lost_vehicles));
  o.lost_nodes(to_i32(c.lost_nodes));
  o.server_zones(to_i32(c.server_zones));
  return o;
}

Command from_idl(const aquafel_idl::Command& c) {
  Command o;
  o.tick = c.tick();
  switch (c.kind()) {
    case aquafel_idl::COMMAND_MOVE: o.kind = CommandKind::kMove; break;
    case aquafel_idl::COMMAND_SAMPLE: o.kind = CommandKind::kSample; break;
    case aquafel_idl::COMMAND_SWITCH: o.kind = CommandKind::kSwitch; break;
    case aquafel_idl::COMMAND_FINISH: o.kind = CommandKind::kFinish; break;
    case aquafel_idl::COMMAND_SHUTDOWN: o.kind = CommandKind::kShutdown; break;
    default: bad("Command: unknown kind " + std::to_string(static_cast<unsigned>(c.kind())));
  }
  o.sample_vehicles = from_i32(c.sample_vehicles());
  o.count = c.count();
  o.attempt = c.attempt();
  o.lost_vehicles = from_i32(c.lost_vehicles());
  o.lost_nodes = from_i32(c.lost_nodes());
  o.server_zones = from_i32(c.server_zones());
  return o;
}

// ---- session: hello, welcome, heartbeat, bye, acks, exploration data ---------------------------

aquafel_idl::RoleKind to_idl(RoleKind r) {
  switch (r) {
    case RoleKind::kServer: return aquafel_idl::ROLE_SERVER;
    case RoleKind::kNode: return aquafel_idl::ROLE_NODE;
    case RoleKind::kVehicle: return aquafel_idl::ROLE_VEHICLE;
  }
  return aquafel_idl::ROLE_SERVER;
}

RoleKind from_idl(aquafel_idl::RoleKind r) {
  switch (r) {
    case aquafel_idl::ROLE_SERVER: return RoleKind::kServer;
    case aquafel_idl::ROLE_NODE: return RoleKind::kNode;
    case aquafel_idl::ROLE_VEHICLE: return RoleKind::kVehicle;
  }
  bad("unknown role kind " + std::to_string(static_cast<unsigned>(r)));
}

namespace {
template <class Idl>
Address address_of(const Idl& m) {
  if (m.id() < 0) bad("negative role id " + std::to_string(m.id()));
  return {from_idl(m.role()), m.id()};
}
template <class Idl>
Idl with_address(const Address& a, std::uint32_t boot) {
  Idl o;
  o.role(to_idl(a.role));
  o.id(a.id);
  o.boot(boot);
  return o;
}
}  // namespace

aquafel_idl::Hello to_idl(const Hello& m) { return with_address<aquafel_idl::Hello>(m.from, m.boot); }
Hello from_idl(const aquafel_idl::Hello& m) { return {address_of(m), m.boot()}; }
aquafel_idl::Heartbeat to_idl(const Heartbeat& m) { return with_address<aquafel_idl::Heartbeat>(m.from, m.boot); }
Heartbeat from_idl(const aquafel_idl::Heartbeat& m) { return {address_of(m), m.boot()}; }
aquafel_idl::Bye to_idl(const Bye& m) { return with_address<aquafel_idl::Bye>(m.from, m.boot); }
Bye from_idl(const aquafel_idl::Bye& m) { return {address_of(m), m.boot()}; }

aquafel_idl::Welcome to_idl(const Welcome& m) {
  aquafel_idl::Welcome o;
  o.to_role(to_idl(m.to.role));
  o.to_id(m.to.id);
  o.boot(m.boot);
  o.server_boot(m.server_boot);
  o.tick(m.tick);
  o.exploiting(m.exploiting);
  o.has_state(m.has_state);
  o.state(to_idl(m.state));
  o.server_zones(to_i32(m.server_zones));
  return o;
}

Welcome from_idl(const aquafel_idl::Welcome& m) {
  Welcome o;
  if (m.to_id() < 0) bad("Welcome: negative id");
  o.to = {from_idl(m.to_role()), m.to_id()};
  o.boot = m.boot();
  o.server_boot = m.server_boot();
  o.tick = m.tick();
  o.exploiting = m.exploiting();
  o.has_state = m.has_state();
  if (o.has_state) o.state = from_idl(m.state());
  o.server_zones = from_i32(m.server_zones());
  return o;
}

aquafel_idl::SampleAck to_idl(const SampleAck& m) {
  aquafel_idl::SampleAck o;
  o.vehicle(m.vehicle);
  o.learner(m.learner);
  o.boot(m.boot);
  o.seqs(std::vector<uint64_t>(m.seqs.begin(), m.seqs.end()));
  return o;
}

SampleAck from_idl(const aquafel_idl::SampleAck& m) {
  SampleAck o;
  o.vehicle = m.vehicle();
  o.learner = m.learner();
  o.boot = m.boot();
  o.seqs.assign(m.seqs().begin(), m.seqs().end());
  return o;
}

aquafel_idl::ExplorationData to_idl(const ExplorationData& m) {
  aquafel_idl::ExplorationData o;
  o.zone(m.zone);
  o.tick(m.tick);
  o.samples().reserve(m.samples.size());
  for (const Sample& s : m.samples) o.samples().push_back(to_idl(s, -1));
  return o;
}

ExplorationData from_idl(const aquafel_idl::ExplorationData& m) {
  ExplorationData o;
  if (m.zone() < 0) bad("ExplorationData: negative zone");
  o.zone = m.zone();
  o.tick = m.tick();
  o.samples.reserve(m.samples().size());
  for (const auto& s : m.samples()) o.samples.push_back(from_idl(s));
  return o;
}

aquafel_idl::Mission to_idl(const MissionInfo& m) {
  aquafel_idl::Mission o;
  o.scenario(m.scenario);
  o.digest(m.digest);
  o.map_name(m.map);
  o.width(m.width);
  o.height(m.height);
  o.vehicles(m.vehicles);
  o.planner(to_string(m.planner));
  o.profile(to_string(m.profile));
  switch (m.phase) {
    case Phase::kExploration: o.phase(aquafel_idl::PHASE_EXPLORATION); break;
    case Phase::kExploitation: o.phase(aquafel_idl::PHASE_EXPLOITATION); break;
    case Phase::kDone: o.phase(aquafel_idl::PHASE_DONE); break;
  }
  o.seed(m.seed);
  o.lockstep(m.lockstep);
  o.tick(m.tick);
  return o;
}

MissionInfo from_idl(const aquafel_idl::Mission& m) {
  MissionInfo o;
  o.scenario = m.scenario();
  o.digest = m.digest();
  o.map = m.map_name();
  o.width = m.width();
  o.height = m.height();
  o.vehicles = m.vehicles();
  if (!parse_planner(m.planner(), &o.planner)) bad("Mission: unknown planner '" + m.planner() + "'");
  if (!parse_profile(m.profile(), &o.profile)) bad("Mission: unknown profile '" + m.profile() + "'");
  switch (m.phase()) {
    case aquafel_idl::PHASE_EXPLORATION: o.phase = Phase::kExploration; break;
    case aquafel_idl::PHASE_EXPLOITATION: o.phase = Phase::kExploitation; break;
    case aquafel_idl::PHASE_DONE: o.phase = Phase::kDone; break;
    default: bad("Mission: unknown phase " + std::to_string(static_cast<unsigned>(m.phase())));
  }
  o.seed = m.seed();
  o.lockstep = m.lockstep();
  o.tick = m.tick();
  return o;
}

aquafel_idl::Status to_idl(const RoleStatus& s) {
  aquafel_idl::Status o;
  o.role(s.role);
  o.id(s.id);
  o.tick(s.tick);
  o.counters().reserve(s.counters.size());
  for (const auto& [name, value] : s.counters) {
    aquafel_idl::Counter c;
    c.name(name);
    c.value(value);
    o.counters().push_back(std::move(c));
  }
  o.text(s.text);
  return o;
}

RoleStatus from_idl(const aquafel_idl::Status& s) {
  RoleStatus o;
  o.role = s.role();
  o.id = s.id();
  o.tick = s.tick();
  o.counters.reserve(s.counters().size());
  for (const auto& c : s.counters()) o.counters.emplace_back(c.name(), c.value());
  o.text = s.text();
  return o;
}

}  // namespace aquafel::dds
