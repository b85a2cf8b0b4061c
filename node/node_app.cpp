#include "node_app.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "aquafel/app/role_run.hpp"
#include "aquafel/core/zone_node.hpp"
#include "aquafel/dds/convert.hpp"
#include "aquafel/dds/endpoint.hpp"
#include "aquafel/dds/participant.hpp"

namespace aquafel::node {
namespace idl = aquafel_idl;
using std::chrono::milliseconds;

struct NodeApp::Impl {
  app::RoleOptions opt;
  io::Scenario scenario;
  LakeMap map;
  MissionConfig mission;
  std::shared_ptr<spdlog::logger> log;
  ZoneNode node;
  int zone;
  dds::Participant participant;
  dds::Reader<idl::Mission> mission_r;
  dds::Reader<idl::Command> command_r;
  dds::Reader<idl::VehicleState> state_r;
  dds::Reader<idl::Sample> sample_r;
  dds::Reader<idl::ZonePlan> plan_r;
  dds::Writer<idl::Guidance> guidance_w;
  dds::Writer<idl::FitReport> report_w;
  dds::Writer<idl::ModelGrid> model_w;
  std::vector<Sample> exploration;  ///< learner -1 samples (the central data set)
  std::vector<Sample> mine;         ///< learner == zone samples not yet learned
  bool active = false;

  Impl(const app::RoleOptions& o, const io::Scenario& s)
      : opt(o),
        scenario(s),
        map(io::scenario_map(s)),
        mission(io::scenario_mission(s, map)),
        log(app::make_logger("node-" + std::to_string(o.id), o.log_level)),
        node(map, mission, o.id),
        zone(o.id),
        participant(app::role_domain(o, s), "aquafel-node-" + std::to_string(o.id),
                    app::role_transport(o, s)),
        mission_r(participant),
        command_r(participant),
        state_r(participant),
        sample_r(participant, dds::ReaderOptions{"", "learner = %0 OR learner = -1",
                                                 {std::to_string(o.id)}}),
        plan_r(participant),
        guidance_w(participant),
        report_w(participant),
        model_w(participant) {
    if (zone >= mission.vehicles)
      throw std::invalid_argument("zone " + std::to_string(zone) + " cannot exist with " +
                                  std::to_string(mission.vehicles) + " vehicles (zones 0.." +
                                  std::to_string(mission.vehicles - 1) + ")");
  }

  milliseconds timeout() const { return milliseconds(static_cast<long>(opt.timeout_s * 1000)); }
  [[noreturn]] void fail(const std::string& what) { throw std::runtime_error(what); }

  void drain_samples() {
    std::vector<idl::Sample> in;
    sample_r.take(in);
    for (const auto& m : in) {
      try {
        Sample s = dds::from_idl(m);
        (m.learner() < 0 ? exploration : mine).push_back(s);
      } catch (const std::exception& e) {
        log->warn("malformed sample dropped: {}", e.what());
      }
    }
  }

  std::vector<VehicleState> wait_states(std::int64_t tick) {
    return app::collect_states(state_r, mission.vehicles, tick, timeout(), *log);
  }

  void report(std::int64_t tick, const FitReport& r) {
    guidance_w.write(dds::to_idl(node.guidance(), tick));
    FitReport out = r;
    out.learner = zone;
    report_w.write(dds::to_idl(out, tick));
  }

  bool realtime() const { return scenario.clock.mode == io::ClockMode::kRealTime; }

  /// Real time: learns each of its vehicles' samples as it arrives, republishes its sub-swarm's
  /// guidance and reports the fitted length-scale to the vehicles (their sampling rule).
  int run_realtime() {
    const int v = mission.vehicles;
    std::vector<VehicleState> latest(v);
    std::vector<bool> have(v, false);
    std::int64_t seq = 0;
    int late = 0;
    std::vector<idl::Command> cmds;
    std::vector<idl::VehicleState> st;
    std::vector<idl::ZonePlan> plans;
    auto last_guidance = std::chrono::steady_clock::now();
    std::uint64_t published_version = 0;
    const auto heartbeat = std::chrono::duration_cast<milliseconds>(std::chrono::duration<double>(
        std::min(0.25, scenario.clock.guidance_timeout_s / scenario.clock.time_scale / 5.0)));
    for (;;) {
      command_r.wait(milliseconds(5));
      cmds.clear();
      command_r.take(cmds);
      for (const auto& ci : cmds) {
        const dds::Command c = dds::from_idl(ci);
        if (c.kind == dds::CommandKind::kFinish && active) {
          const ZoneModel m = node.model(mission.zone_models_whole_lake);
          model_w.write(dds::to_idl(m, mission.model_float32 ? dds::ModelEncoding::kFloat32
                                                             : dds::ModelEncoding::kFloat64,
                                    1, c.tick));
          model_w.wait_for_acks(timeout());
        } else if (c.kind == dds::CommandKind::kShutdown) {
          log->info("mission over: {} fits, {} samples in the zone model, {} late exploration samples",
                    node.num_fits(), node.num_samples(), late);
          return 0;
        }
      }
      st.clear();
      state_r.take(st);
      for (const auto& m : st)
        if (m.vehicle() >= 0 && m.vehicle() < v) latest[m.vehicle()] = dds::from_idl(m), have[m.vehicle()] = true;
      plans.clear();
      plan_r.take(plans);
      if (!plans.empty() && !active) {
        const ZonePlan plan = dds::from_idl(plans.back());
        if (zone < plan.zones.size()) {
          for (const Sample& smp : exploration) node.on_exploration_sample(smp);
          node.on_plan(plan);
          active = true;
          log->info("zone {}: {} vehicles, {} exploration samples", zone, node.members().size(), exploration.size());
        } else {
          log->info("the plan has {} zones: zone node {} stays idle", plan.zones.size(), zone);
        }
      }
      const std::size_t before = exploration.size();
      drain_samples();
      if (active) late += static_cast<int>(exploration.size() - before);
      if (!active) continue;
      bool changed = false;
      for (const Sample& smp : mine) {
        if (!node.on_sample(smp)) {
          log->warn("sample rejected: {}", node.last_rejection());
          continue;
        }
        FitReport r = node.end_sampling_event();
        r.learner = zone;
        report_w.write(dds::to_idl(r, ++seq));
        changed = true;
      }
      mine.clear();
      if (std::all_of(have.begin(), have.end(), [](bool b) { return b; })) node.on_states(latest);
      const auto now = std::chrono::steady_clock::now();
      if (((changed || node.guidance().version != published_version) && now - last_guidance > milliseconds(20)) ||
          now - last_guidance > heartbeat) {  // heartbeat for the vehicles' failsafe
        guidance_w.write(dds::to_idl(node.guidance(), ++seq));
        published_version = node.guidance().version;
        last_guidance = now;
      }
    }
  }

  int run() {
    std::vector<idl::Mission> ms;
    if (mission_r.take_n(ms, 1, timeout()) == 0) fail("no mission announced by a server");
    if (!command_r.wait_for_writers(1, timeout()) ||
        !state_r.wait_for_writers(static_cast<std::size_t>(mission.vehicles), timeout()) ||
        !sample_r.wait_for_writers(static_cast<std::size_t>(mission.vehicles), timeout()) ||
        !report_w.wait_for_readers(1, timeout()))
      fail("server / vehicles did not join in time");
    report(0, FitReport{});  // hello: ready for the first command
    log->info("zone node {} ready", zone);
    if (realtime()) return run_realtime();
    std::vector<idl::Command> cmds;
    for (;;) {
      cmds.clear();
      if (command_r.take_n(cmds, 1, timeout()) == 0) fail("the server went silent");
      const dds::Command c = dds::from_idl(cmds.front());
      switch (c.kind) {
        case dds::CommandKind::kSample: {
          if (!active) break;
          int expected = 0;
          for (int v : c.sample_vehicles) expected += node.is_member(v);
          const auto deadline = std::chrono::steady_clock::now() + timeout();
          auto have = [&]() {
            return std::count_if(mine.begin(), mine.end(), [&](const Sample& s) { return s.tick == c.tick; });
          };
          while (have() < expected) {
            if (!sample_r.wait(milliseconds(200)) && std::chrono::steady_clock::now() > deadline)
              fail("timed out waiting for zone samples of tick " + std::to_string(c.tick));
            drain_samples();
          }
          std::vector<Sample> now;
          for (const auto& s : mine)
            if (s.tick == c.tick) now.push_back(s);
          mine.erase(std::remove_if(mine.begin(), mine.end(), [&](const Sample& s) { return s.tick == c.tick; }),
                     mine.end());
          std::sort(now.begin(), now.end(), [](const Sample& a, const Sample& b) { return a.vehicle < b.vehicle; });
          for (const Sample& s : now)
            if (!node.on_sample(s)) log->warn("sample rejected: {}", node.last_rejection());
          report(c.tick, node.end_sampling_event());
          break;
        }
        case dds::CommandKind::kMove: {
          drain_samples();
          if (!active) break;
          node.on_states(wait_states(c.tick));
          report(c.tick, FitReport{});
          break;
        }
        case dds::CommandKind::kSwitch: {
          const ZonePlan plan = app::wait_zone_plan(plan_r, c.tick, timeout());
          const auto deadline = std::chrono::steady_clock::now() + timeout();
          if (zone >= plan.zones.size()) {
            log->info("the plan has {} zones: zone node {} stays idle", plan.zones.size(), zone);
            break;
          }
          // Every exploration sample the server learned from, in the server's order.
          while (static_cast<std::int64_t>(exploration.size()) < c.count) {
            if (!sample_r.wait(milliseconds(200)) && std::chrono::steady_clock::now() > deadline)
              fail("timed out waiting for the exploration samples (" + std::to_string(exploration.size()) +
                   " of " + std::to_string(c.count) + ")");
            drain_samples();
          }
          std::stable_sort(exploration.begin(), exploration.end(), [](const Sample& a, const Sample& b) {
            return a.tick != b.tick ? a.tick < b.tick : a.vehicle < b.vehicle;
          });
          for (const Sample& s : exploration) node.on_exploration_sample(s);
          node.on_plan(plan);
          active = true;
          node.on_states(wait_states(c.tick));
          report(c.tick, FitReport{});
          log->info("zone {}: {} vehicles, {} exploration samples", zone, node.members().size(),
                    exploration.size());
          break;
        }
        case dds::CommandKind::kFinish: {
          if (!active) break;
          const ZoneModel m = node.model(mission.zone_models_whole_lake);
          model_w.write(dds::to_idl(m, mission.model_float32 ? dds::ModelEncoding::kFloat32
                                                             : dds::ModelEncoding::kFloat64,
                                    1, c.tick));
          model_w.wait_for_acks(timeout());
          break;
        }
        case dds::CommandKind::kShutdown:
          log->info("mission over: {} fits, {} samples in the zone model, {} rejected", node.num_fits(),
                    node.num_samples(), node.rejected_samples());
          return 0;
      }
    }
  }
};

NodeApp::NodeApp(const app::RoleOptions& o, const io::Scenario& s) : impl_(std::make_unique<Impl>(o, s)) {}
NodeApp::~NodeApp() = default;

int NodeApp::run() {
  Impl& m = *impl_;
  return app::run_role(m.opt, *m.log, "node", m.zone, m.participant, [&m]() { return m.run(); });
}

}  // namespace aquafel::node
