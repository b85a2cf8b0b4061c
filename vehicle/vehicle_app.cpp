#include "vehicle_app.hpp"

#include <cmath>
#include <thread>
#include <fstream>
#include <iomanip>

#include "aquafel/core/watchdog.hpp"
#include "onboard.hpp"

#include <chrono>
#include <map>
#include <filesystem>
#include <stdexcept>

#include "aquafel/app/role_run.hpp"
#include "aquafel/core/simulator.hpp"
#include "aquafel/dds/convert.hpp"
#include "aquafel/dds/endpoint.hpp"
#include "aquafel/dds/participant.hpp"

namespace aquafel::vehicle {
namespace idl = aquafel_idl;
using std::chrono::milliseconds;

/// In real time each vehicle stops exactly at its budget and the server ends the mission when
/// all did (there is no fleet-wide check interval).
MissionConfig realtime_mission(MissionConfig m, const io::Scenario& s) {
  if (s.clock.mode == io::ClockMode::kRealTime) m.clip_to_budget = true;
  return m;
}

/// Waypoints on the DDS topic "aquafel/waypoint" (for a bridge process on the boat).
class TopicWaypoints : public WaypointOutput {
 public:
  TopicWaypoints(const dds::Participant& p, const LakeMap& map, int vehicle) : w_(p), map_(&map), vehicle_(vehicle) {}
  void send(Vec2 c, bool hold) override {
    idl::Waypoint m;
    double lat = NAN, lon = NAN;
    map_->lonlat_from_cells(c, &lon, &lat);
    m.vehicle(vehicle_);
    m.seq(seq_++);
    m.x(c.x);
    m.y(c.y);
    m.lat(lat);
    m.lon(lon);
    m.hold(hold);
    w_.write(m);
  }

 private:
  dds::Writer<idl::Waypoint> w_;
  const LakeMap* map_;
  int vehicle_;
  std::uint64_t seq_ = 0;
};

struct VehicleApp::Impl {
  app::RoleOptions opt;
  io::Scenario scenario;
  LakeMap map;
  MissionConfig mission;
  GroundTruth truth;
  std::shared_ptr<spdlog::logger> log;
  WaterKeeper keeper;
  MissionClock clock;
  std::unique_ptr<Sensor> sensor;
  std::unique_ptr<PositionSource> position;
  std::unique_ptr<WaypointOutput> waypoints;
  std::unique_ptr<std::ofstream> store;  ///< every sample taken: the vehicle's local record
  std::unique_ptr<VehicleAgent> agent;
  dds::Participant participant;
  dds::Reader<idl::Mission> mission_r;
  dds::Reader<idl::Command> command_r;
  dds::Reader<idl::Guidance> guidance_r;
  dds::Reader<idl::ZonePlan> plan_r;
  dds::Writer<idl::VehicleState> state_w;
  dds::Writer<idl::Sample> sample_w;
  std::map<int, std::pair<std::int64_t, Guidance>> guidance;  ///< swarm -> (tick, guidance)
  ZonePlan plan;
  bool exploiting = false;
  int id;
  /// Distinguishes this process's samples from those of an earlier run of the same vehicle
  /// (vehicle, boot, seq): the wall clock at start.
  std::uint32_t boot = static_cast<std::uint32_t>(
      std::chrono::duration_cast<std::chrono::seconds>(std::chrono::system_clock::now().time_since_epoch()).count());

  Impl(const app::RoleOptions& o, const io::Scenario& s)
      : opt(o),
        scenario(s),
        map(io::scenario_map(s)),
        mission(realtime_mission(io::scenario_mission(s, map), s)),
        truth(io::scenario_truth(s, map)),
        log(app::make_logger("vehicle-" + std::to_string(o.id), o.log_level)),
        keeper(map, mission.projection),
        sensor(make_sensor(o.sensor, truth, clock)),
        position(make_position_source(o.position, map)),
        waypoints(o.waypoints == "dds" ? nullptr : make_waypoint_output(o.waypoints, map)),
        participant(app::role_domain(o, s), "aquafel-vehicle-" + std::to_string(o.id),
                    app::role_transport(o, s)),
        mission_r(participant),
        command_r(participant),
        guidance_r(participant),
        plan_r(participant),
        state_w(participant),
        sample_w(participant),
        id(o.id) {
    if (id >= mission.vehicles)
      throw std::invalid_argument("vehicle id " + std::to_string(id) + " is outside the fleet of " +
                                  std::to_string(mission.vehicles) + " (ids 0.." +
                                  std::to_string(mission.vehicles - 1) + ")");
    if (o.waypoints == "dds") waypoints = std::make_unique<TopicWaypoints>(participant, map, id);
    const auto starts = mission_starts(mission, keeper);
    agent = std::make_unique<VehicleAgent>(id, starts[id], keeper, vehicle_config(mission, id),
                                           vehicle_seed(mission, id), *sensor);
    if (!o.out.empty()) {
      std::filesystem::create_directories(o.out);
      store = std::make_unique<std::ofstream>(o.out + "/samples.csv");
      *store << "mission_s,vehicle,boot,seq,x_cells,y_cells,lat,lon,value,status\n";
    }
  }

  void record(const Sample& smp, const char* status) {
    if (!store) return;
    double lat = NAN, lon = NAN;
    map.lonlat_from_cells(smp.position, &lon, &lat);
    *store << clock.now << ',' << smp.vehicle << ',' << smp.boot << ',' << smp.seq << ',' << smp.position.x << ','
           << smp.position.y << ',' << std::setprecision(10) << lat << ',' << lon << std::setprecision(6) << ','
           << smp.value << ',' << status << '\n';
    store->flush();
  }

  milliseconds timeout() const { return milliseconds(static_cast<long>(opt.timeout_s * 1000)); }
  [[noreturn]] void fail(const std::string& what) { throw std::runtime_error(what); }

  void drain_guidance() {
    std::vector<idl::Guidance> in;
    guidance_r.take(in);
    for (const auto& g : in) {
      if (g.version() == 0) continue;  // a learner's placeholder before it has targets
      auto& slot = guidance[g.swarm()];
      if (g.tick() >= slot.first) slot = {g.tick(), dds::from_idl(g)};
    }
  }

  const Guidance& guidance_at_least(int swarm, std::int64_t tick) {
    const auto deadline = std::chrono::steady_clock::now() + timeout();
    for (;;) {
      drain_guidance();
      auto it = guidance.find(swarm);
      if (it != guidance.end() && it->second.first >= tick) return it->second.second;
      if (std::chrono::steady_clock::now() > deadline)
        fail("no guidance for swarm " + std::to_string(swarm) + " of tick " + std::to_string(tick));
      guidance_r.wait(milliseconds(100));
    }
  }

  void publish_state(std::int64_t tick) {
    VehicleState s = agent->state();
    s.tick = tick;
    if (!state_w.write(dds::to_idl(s))) fail("state not written");
  }

  bool realtime() const { return scenario.clock.mode == io::ClockMode::kRealTime; }

  /// Real time: the vehicle runs on its own clock. A PSO step of length d cells takes
  /// d * cell_size / speed seconds of mission time; mission time = wall time * time_scale. It
  /// samples by its own rule (its distance since its last sample >= lambda * the length-scale of
  /// its learner's latest fit), with the latest guidance it has.
  int run_realtime() {
    dds::Reader<idl::FitReport> reports(participant);
    const double cell_s = map.cell_size_m() / scenario.clock.speed_mps;  // s per cell
    const double scale = scenario.clock.time_scale;
    const auto start = std::chrono::steady_clock::now();
    GuidanceWatchdog watchdog(scenario.clock.guidance_timeout_s);
    double next_step = 0.0, last_sample = -1e300, last_hold_sample = -1e300, ls = mission.gp.length_scale;
    std::int64_t tick = 0, seen_tick = -1;
    std::uint64_t seen_version = 0;
    bool reported_done = false;
    std::vector<Sample> held;  // samples taken while holding, sent when guidance returns
    std::vector<idl::Command> cmds;
    std::vector<idl::FitReport> rep;
    std::vector<idl::ZonePlan> plans;
    auto learner = [&]() { return exploiting && mission.federated() ? plan.assignment.at(id) : -1; };
    auto sample_now = [&](bool hold) {
      Sample smp = agent->take_sample(tick);
      smp.boot = boot;
      if (hold) {
        held.push_back(smp);
        record(smp, "held");
      } else {
        if (!sample_w.write(dds::to_idl(smp, learner()))) fail("sample not written");
        record(smp, "sent");
        last_sample = agent->state().distance;
      }
    };
    if (position) {
      log->info("position from {}: waiting for a fix", position->describe());
      const auto deadline = std::chrono::steady_clock::now() + timeout();
      for (;;) {
        if (auto p = position->poll()) {
          agent->observe_position(*p, false);
          log->info("first fix at ({:.1f}, {:.1f}) cells", p->x, p->y);
          break;
        }
        if (std::chrono::steady_clock::now() > deadline) fail("no position fix from " + position->describe());
        std::this_thread::sleep_for(milliseconds(20));
      }
    }
    sample_now(false);
    publish_state(tick);
    for (;;) {
      command_r.wait(milliseconds(2));
      clock.now = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() * scale;
      const double now = clock.now;
      cmds.clear();
      command_r.take(cmds);
      for (const auto& c : cmds)
        if (dds::from_idl(c).kind == dds::CommandKind::kShutdown) {
          log->info("mission over: {:.1f} km travelled, failsafe tripped {} times", agent->state().distance *
                    map.cell_size_m() / 1000, watchdog.trips());
          return 0;
        }
      rep.clear();
      reports.take(rep);
      for (const auto& r : rep)
        for (std::size_t i = 0; i < r.vehicles().size(); ++i)
          if (r.vehicles()[i] == id) ls = r.length_scales()[i];
      plans.clear();
      plan_r.take(plans);
      if (!plans.empty() && !exploiting) {
        plan = dds::from_idl(plans.back());
        agent->on_zone_plan(plan, mission.zone_memory);
        exploiting = true;
        seen_tick = -1;
        log->info("assigned to zone {}", plan.assignment.at(id));
      }
      drain_guidance();
      const int swarm = exploiting ? plan.assignment.at(id) : -1;
      auto it = guidance.find(swarm);
      if (it != guidance.end() && (it->second.first != seen_tick || it->second.second.version != seen_version)) {
        seen_tick = it->second.first;
        seen_version = it->second.second.version;
        const bool was_holding = watchdog.state() == GuidanceWatchdog::State::kHolding;
        watchdog.on_guidance(now);
        if (was_holding) {
          log->warn("failsafe cleared: guidance is back; sending {} samples taken while holding", held.size());
          for (const Sample& h : held) sample_w.write(dds::to_idl(h, learner()));
          held.clear();
        }
      }
      bool moved = false;
      if (position)
        if (auto p = position->poll()) agent->observe_position(*p), moved = true;
      if (agent->state().done) {
        if (!reported_done) publish_state(++tick), reported_done = true;
        continue;
      }
      const auto state = watchdog.update(now);
      if (state == GuidanceWatchdog::State::kHolding) {
        if (now - last_hold_sample >= opt.hold_sample_s) {
          if (held.empty())
            log->warn("failsafe: guidance {:.0f} s old (limit {:.0f} s): holding position, sampling locally",
                      watchdog.age(now), scenario.clock.guidance_timeout_s);
          if (waypoints) waypoints->send(agent->state().position, true);
          sample_now(true);
          publish_state(tick);  // still alive, holding
          last_hold_sample = now;
        }
        continue;
      }
      if (moved && state == GuidanceWatchdog::State::kNormal) {
        // The boat moved on its own (GPS): the sampling rule is about distance travelled.
        if (agent->state().distance - last_sample >= mission.lambda * ls) sample_now(false);
        publish_state(++tick);
      }
      if (state != GuidanceWatchdog::State::kNormal || now < next_step) continue;
      const double before = agent->state().distance;
      if (position) {
        // A real boat: plan the next waypoint, hand it to the autopilot, let GPS say where we are.
        const Vec2 wp = agent->plan_step(it->second.second);
        if (waypoints) waypoints->send(wp, false);
        next_step = std::max(next_step, now) + std::max(1.0, distance(agent->state().position, wp)) * cell_s;
      } else {
        agent->step(it->second.second, tick + 1);
        if (waypoints) waypoints->send(agent->state().position, false);
        next_step = std::max(next_step, now) + std::max(0.25, agent->state().distance - before) * cell_s;
      }
      ++tick;
      if (agent->state().distance - last_sample >= mission.lambda * ls) sample_now(false);
      publish_state(tick);
    }
  }

  int run() {
    // Wait for the mission, then for the server (and zone nodes) to read us.
    std::vector<idl::Mission> ms;
    if (mission_r.take_n(ms, 1, timeout()) == 0) fail("no mission announced by a server");
    const auto info = dds::from_idl(ms.back());
    if (info.vehicles != mission.vehicles)
      fail("the server's mission has " + std::to_string(info.vehicles) + " vehicles, this scenario " +
           std::to_string(mission.vehicles));
    const std::size_t learners = 1 + (mission.federated() ? mission.vehicles : 0);
    if (!state_w.wait_for_readers(learners, timeout()) || !sample_w.wait_for_readers(learners, timeout()) ||
        !command_r.wait_for_writers(1, timeout()))
      fail("server / zone nodes did not subscribe in time");
    log->info("joined mission {} as vehicle {} at ({:.1f}, {:.1f})", info.scenario, id,
              agent->state().position.x, agent->state().position.y);
    if (realtime()) return run_realtime();
    publish_state(0);
    std::vector<idl::Command> cmds;
    for (;;) {
      cmds.clear();
      if (command_r.take_n(cmds, 1, timeout()) == 0) fail("the server went silent");
      const dds::Command c = dds::from_idl(cmds.front());
      switch (c.kind) {
        case dds::CommandKind::kMove: {
          const int swarm = exploiting ? plan.assignment.at(id) : -1;
          const Guidance& g = guidance_at_least(swarm, c.tick - 1);
          agent->step(g, c.tick);
          publish_state(c.tick);
          break;
        }
        case dds::CommandKind::kSample: {
          for (int v : c.sample_vehicles)
            if (v == id) {
              Sample s = agent->take_sample(c.tick);
              s.boot = boot;
              record(s, "sent");
              const int learner = exploiting && mission.federated() ? plan.assignment.at(id) : -1;
              if (!sample_w.write(dds::to_idl(s, learner))) fail("sample not written");
            }
          break;
        }
        case dds::CommandKind::kSwitch: {
          plan = app::wait_zone_plan(plan_r, c.tick, timeout());
          agent->on_zone_plan(plan, mission.zone_memory);
          exploiting = true;
          log->info("assigned to zone {}", plan.assignment.at(id));
          publish_state(c.tick);
          break;
        }
        case dds::CommandKind::kFinish:
          break;
        case dds::CommandKind::kShutdown:
          log->info("mission over: {:.1f} km travelled", agent->state().distance * map.cell_size_m() / 1000);
          return 0;
      }
    }
  }
};

VehicleApp::VehicleApp(const app::RoleOptions& o, const io::Scenario& s)
    : impl_(std::make_unique<Impl>(o, s)) {}
VehicleApp::~VehicleApp() = default;

int VehicleApp::run() {
  Impl& m = *impl_;
  return app::run_role(m.opt, *m.log, "vehicle", m.id, m.participant, [&m]() { return m.run(); });
}

}  // namespace aquafel::vehicle
