#include "vehicle_app.hpp"

#include <chrono>
#include <map>
#include <filesystem>
#include <stdexcept>

#include "aquafel/app/results.hpp"
#include "aquafel/core/simulator.hpp"
#include "aquafel/dds/convert.hpp"
#include "aquafel/dds/endpoint.hpp"
#include "aquafel/dds/participant.hpp"

namespace aquafel::vehicle {
namespace idl = aquafel_idl;
using std::chrono::milliseconds;

struct VehicleApp::Impl {
  app::RoleOptions opt;
  io::Scenario scenario;
  LakeMap map;
  MissionConfig mission;
  GroundTruth truth;
  std::shared_ptr<spdlog::logger> log;
  WaterKeeper keeper;
  TruthSensor sensor;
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

  Impl(const app::RoleOptions& o, const io::Scenario& s)
      : opt(o),
        scenario(s),
        map(io::scenario_map(s)),
        mission(io::scenario_mission(s, map)),
        truth(io::scenario_truth(s, map)),
        log(app::make_logger("vehicle-" + std::to_string(o.id), o.log_level)),
        keeper(map, mission.projection),
        sensor(truth),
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
    const auto starts = mission_starts(mission, keeper);
    agent = std::make_unique<VehicleAgent>(id, starts[id], keeper, vehicle_config(mission, id),
                                           vehicle_seed(mission, id), sensor);
  }

  milliseconds timeout() const { return milliseconds(static_cast<long>(opt.timeout_s * 1000)); }
  [[noreturn]] void fail(const std::string& what) { throw std::runtime_error(what); }

  void drain_guidance() {
    std::vector<idl::Guidance> in;
    guidance_r.take(in);
    for (const auto& g : in) {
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
              const int learner = exploiting && mission.federated() ? plan.assignment.at(id) : -1;
              if (!sample_w.write(dds::to_idl(s, learner))) fail("sample not written");
            }
          break;
        }
        case dds::CommandKind::kSwitch: {
          std::vector<idl::ZonePlan> in;
          const auto deadline = std::chrono::steady_clock::now() + timeout();
          bool have = false;
          while (!have) {
            in.clear();
            plan_r.take_n(in, 1, milliseconds(200));
            for (const auto& p : in)
              if (p.tick() == c.tick) plan = dds::from_idl(p), have = true;
            if (!have && std::chrono::steady_clock::now() > deadline) fail("no zone plan for the switch");
          }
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
  int code = 0;
  try {
    code = m.run();
  } catch (const std::exception& e) {
    m.log->error("{}", e.what());
    code = 1;
  }
  if (!m.opt.out.empty()) {
    std::filesystem::create_directories(m.opt.out);
    app::write_traffic(m.opt.out + "/traffic.json", "vehicle", m.id, m.participant.traffic_report());
  }
  return code;
}

}  // namespace aquafel::vehicle
