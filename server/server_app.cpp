#include "server_app.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>
#include <thread>

#include "aquafel/app/id_claim.hpp"
#include "aquafel/app/results.hpp"
#include "aquafel/app/role_run.hpp"
#include "aquafel/dds/convert.hpp"
#include "aquafel/dds/endpoint.hpp"
#include "aquafel/dds/participant.hpp"

namespace aquafel::server {
namespace idl = aquafel_idl;
using std::chrono::milliseconds;

struct ServerApp::Impl {
  app::RoleOptions opt;
  io::Scenario scenario;
  LakeMap map;
  MissionConfig mission;
  std::shared_ptr<spdlog::logger> log;
  dds::Participant participant;
  dds::Writer<idl::Mission> mission_w;
  dds::Writer<idl::Command> command_w;
  dds::Writer<idl::Guidance> guidance_w;
  dds::Writer<idl::ZonePlan> plan_w;
  dds::Reader<idl::VehicleState> state_r;
  dds::Reader<idl::Sample> sample_r;
  dds::Reader<idl::FitReport> report_r;
  dds::Reader<idl::ModelGrid> model_r;
  std::unique_ptr<dds::Writer<idl::FitReport>> report_w;  ///< real time: length-scales for the vehicles' sampling rule
  MissionServer server;
  int v;
  int nodes;          ///< zone-node processes expected (federated: one per possible zone)
  std::int64_t cmd = 0;  ///< command counter (the tick on the wire)
  RunResult result;
  std::vector<std::vector<Vec2>> tracks;
  int node_fits = 0;

  Impl(const app::RoleOptions& o, const io::Scenario& s)
      : opt(o),
        scenario(s),
        map(io::scenario_map(s)),
        mission(io::scenario_mission(s, map)),
        log(app::make_logger("server", o.log_level)),
        participant(app::role_domain(o, s), "aquafel-server", app::role_transport(o, s)),
        mission_w(participant),
        command_w(participant),
        guidance_w(participant),
        plan_w(participant),
        state_r(participant),
        sample_r(participant, dds::ReaderOptions{"", "learner = %0", {"-1"}}),
        report_r(participant),
        model_r(participant),
        server(map, mission),
        v(mission.vehicles),
        nodes(mission.federated() ? mission.vehicles : 0),
        tracks(mission.vehicles) {}

  milliseconds timeout() const { return milliseconds(static_cast<long>(opt.timeout_s * 1000)); }

  [[noreturn]] void fail(const std::string& what) { throw std::runtime_error(what); }

  void send(dds::CommandKind kind, const std::vector<int>& list = {}, std::int64_t count = 0) {
    ++cmd;
    dds::Command c;
    c.tick = cmd;
    c.kind = kind;
    c.sample_vehicles = list;
    c.count = count;
    if (!command_w.write(dds::to_idl(c))) fail("command " + std::string(dds::to_string(kind)) + " not written");
    log->debug("command {} {}", cmd, dds::to_string(kind));
  }

  std::vector<VehicleState> wait_states(std::int64_t tick) {
    return app::collect_states(state_r, v, tick, timeout(), *log);
  }

  std::vector<FitReport> wait_reports(std::int64_t tick, int count) {
    std::vector<FitReport> out;
    std::set<int> seen;
    const auto deadline = std::chrono::steady_clock::now() + timeout();
    std::vector<idl::FitReport> in;
    while (static_cast<int>(seen.size()) < count) {
      if (!report_r.wait(milliseconds(200)) && std::chrono::steady_clock::now() > deadline)
        fail("timed out waiting for zone-node reports of tick " + std::to_string(tick));
      in.clear();
      report_r.take(in);
      for (const auto& m : in)
        if (m.tick() == tick && m.learner() >= 0 && m.learner() < count && seen.insert(m.learner()).second)
          out.push_back(dds::from_idl(m));
    }
    std::sort(out.begin(), out.end(), [](const FitReport& a, const FitReport& b) { return a.learner < b.learner; });
    return out;
  }

  /// Lock-step: stamped with the command it answers. Real time: with a publication counter, so
  /// a vehicle can tell fresh guidance (its failsafe watchdog) from an old copy.
  void publish_guidance(std::int64_t stamp = -1) {
    for (const Guidance& g : server.guidance()) {
      if (server.phase() == Phase::kExploitation && g.swarm < 0) continue;
      if (server.phase() == Phase::kExploitation && mission.federated()) continue;
      guidance_w.write(dds::to_idl(g, stamp >= 0 ? stamp : cmd));
    }
  }

  int active_nodes() const {
    return server.phase() == Phase::kExploitation && mission.federated() ? server.zone_plan().zones.size() : 0;
  }

  void record(const std::vector<VehicleState>& states) {
    for (const auto& s : states) {
      auto& t = tracks[s.vehicle];
      if (t.empty() || !(t.back() == s.position)) t.push_back(s.position);
    }
  }

  bool realtime() const { return scenario.clock.mode == io::ClockMode::kRealTime; }

  void startup() {
    // Peers: every vehicle (and zone node) reads commands; every vehicle writes states.
    dds::MissionInfo info;
    info.scenario = scenario.name;
    info.map = map.name();
    info.width = map.width();
    info.height = map.height();
    info.vehicles = v;
    info.planner = mission.planner;
    info.profile = mission.profile;
    info.seed = mission.seed;
    info.lockstep = !realtime();
    mission_w.write(dds::to_idl(info));
    log->info("mission {}: {} vehicles, {} zone nodes expected, planner {}, profile {}", scenario.name, v,
              nodes, to_string(mission.planner), to_string(mission.profile));
    // Wait for the fleet, answering id claims (--id auto) meanwhile.
    app::IdBroker broker(participant, v, nodes);
    const auto deadline = std::chrono::steady_clock::now() + timeout();
    while (command_w.matched() < static_cast<std::size_t>(v + nodes)) {
      broker.serve();
      if (std::chrono::steady_clock::now() > deadline)
        fail("not every vehicle / zone node joined: command readers " + std::to_string(command_w.matched()) +
             " of " + std::to_string(v + nodes));
      std::this_thread::sleep_for(milliseconds(20));
    }
    broker.serve();
    if (nodes > 0) wait_reports(0, nodes);  // each node's hello (tick 0) once it is ready
  }

  void finish(int samples);
  void run_realtime();

  void run_mission() {
    if (realtime()) return run_realtime();
    startup();
    std::vector<VehicleState> states = wait_states(0);
    record(states);
    Step step = server.start(states);
    int samples = 0;
    while (step != Step::kFinish) {
      switch (step) {
        case Step::kSample: {
          const std::vector<int> list = server.sampling_vehicles();
          send(dds::CommandKind::kSample, list);
          int mine = 0;
          for (int i : list) mine += server.learner_of(i) < 0;
          samples += static_cast<int>(list.size());
          std::vector<Sample> got;
          const auto deadline = std::chrono::steady_clock::now() + timeout();
          std::vector<idl::Sample> in;
          while (static_cast<int>(got.size()) < mine) {
            if (!sample_r.wait(milliseconds(200)) && std::chrono::steady_clock::now() > deadline)
              fail("timed out waiting for samples of tick " + std::to_string(cmd));
            in.clear();
            sample_r.take(in);
            for (const auto& m : in) {
              if (m.tick() != cmd) continue;
              try {
                got.push_back(dds::from_idl(m));
              } catch (const std::exception& e) {
                log->warn("malformed sample dropped: {}", e.what());
              }
            }
          }
          std::sort(got.begin(), got.end(), [](const Sample& a, const Sample& b) { return a.vehicle < b.vehicle; });
          for (const Sample& s : got)
            if (!server.on_sample(s)) log->warn("sample rejected: {}", server.last_rejection());
          for (const FitReport& r : wait_reports(cmd, active_nodes())) {
            node_fits += r.fits;
            server.on_fit_report(r);
          }
          step = server.after_sampling();
          publish_guidance();
          break;
        }
        case Step::kMove: {
          send(dds::CommandKind::kMove);
          states = wait_states(cmd);
          record(states);
          const int n = active_nodes();
          step = server.after_move(states);
          wait_reports(cmd, n);
          publish_guidance();
          ++result.iterations;
          break;
        }
        case Step::kSwitch: {
          const std::int64_t count = static_cast<std::int64_t>(server.central_samples().size());
          send(dds::CommandKind::kSwitch, {}, count);
          plan_w.write(dds::to_idl(server.zone_plan(), cmd));
          result.switch_samples = server.num_switch_samples();
          states = wait_states(cmd);
          server.on_vehicle_states(states);
          wait_reports(cmd, active_nodes());
          publish_guidance();
          log->info("phase switch at tick {}: {} zones, assignment of the fleet published",
                    cmd, server.zone_plan().zones.size());
          step = Step::kMove;
          break;
        }
        case Step::kFinish:
          break;
      }
    }
    finish(samples);
  }
};

void ServerApp::Impl::finish(int samples) {
  const int zones = mission.federated() ? server.zone_plan().zones.size() : 0;
  send(dds::CommandKind::kFinish);
  std::set<int> seen;
  const auto deadline = std::chrono::steady_clock::now() + timeout();
  std::vector<idl::ModelGrid> in;
  while (static_cast<int>(seen.size()) < zones) {
    if (!model_r.wait(milliseconds(200)) && std::chrono::steady_clock::now() > deadline)
      fail("timed out waiting for zone models");
    in.clear();
    model_r.take(in);
    for (const auto& m : in) {
      if (m.tick() != cmd || m.zone() < 0 || m.zone() >= zones || !seen.insert(m.zone()).second) continue;
      server.on_zone_model(dds::from_idl(m));
    }
  }
  server.final_map(result.mean, result.stddev);
  result.plan = server.zone_plan();
  result.tracks = tracks;
  result.distances = server.distances();
  result.samples = samples;
  result.fits = server.central().num_fits() + node_fits;
  result.rejected_samples = server.rejected_samples();
  send(dds::CommandKind::kShutdown);
  command_w.wait_for_acks(milliseconds(3000));
}

// Real time: no ticks. Vehicles move on their own clocks and sample by their own rule; the
// server learns every sample as it arrives, republishes guidance, switches phase when a vehicle
// reached the exploration distance and ends when every vehicle reported its budget reached.
void ServerApp::Impl::run_realtime() {
  report_w = std::make_unique<dds::Writer<idl::FitReport>>(participant);
  startup();
  int samples = 0;
  std::int64_t seq = 0;
  auto last_heard = std::chrono::steady_clock::now();
  auto last_guidance = last_heard;
  std::vector<idl::VehicleState> states_in;
  std::vector<idl::Sample> samples_in;
  std::vector<idl::FitReport> reports_in;
  bool guidance_dirty = false, was_paused = false;
  // Well inside the vehicles' failsafe timeout at this time scale (and at most 250 ms).
  const auto heartbeat = std::chrono::duration_cast<milliseconds>(std::chrono::duration<double>(
      std::min(0.25, scenario.clock.guidance_timeout_s / scenario.clock.time_scale / 5.0)));
  const auto started = std::chrono::steady_clock::now();
  while (!server.all_done()) {
    state_r.wait(milliseconds(5));
    const auto now = std::chrono::steady_clock::now();
    states_in.clear();
    samples_in.clear();
    reports_in.clear();
    state_r.take(states_in);
    sample_r.take(samples_in);
    report_r.take(reports_in);
    if (!states_in.empty() || !samples_in.empty()) last_heard = now;
    for (const auto& m : states_in) {
      try {
        const VehicleState st = dds::from_idl(m);
        server.on_state(st);
        record({st});
        guidance_dirty = true;
      } catch (const std::exception& e) {
        log->warn("malformed state dropped: {}", e.what());
      }
    }
    for (const auto& m : samples_in) {
      Sample smp;
      try {
        smp = dds::from_idl(m);
      } catch (const std::exception& e) {
        log->warn("malformed sample dropped: {}", e.what());
        continue;
      }
      ++samples;
      if (!server.on_sample(smp)) {
        log->warn("sample rejected: {}", server.last_rejection());
        continue;
      }
      FitReport r;
      r.learner = -1;
      r.vehicles = {smp.vehicle};
      r.length_scales = {server.central().length_scale()};
      r.fits = 1;
      report_w->write(dds::to_idl(r, ++seq));
      guidance_dirty = true;
    }
    for (const auto& m : reports_in)
      if (m.learner() >= 0) {
        const FitReport r = dds::from_idl(m);
        server.on_fit_report(r);
        node_fits += r.fits;
        samples += static_cast<int>(r.vehicles.size());
      }
    if (!samples_in.empty()) server.refresh_guidance();
    if (server.exploration_over()) {
      server.begin_exploitation();
      result.switch_samples = server.num_switch_samples();
      plan_w.write(dds::to_idl(server.zone_plan(), ++seq));
      log->info("phase switch: {} zones from {} exploration samples", server.zone_plan().zones.size(),
                server.central().num_samples());
      guidance_dirty = true;
    }
    const double since = std::chrono::duration<double>(now - started).count();
    const bool paused = opt.pause_guidance_at_s >= 0 && since >= opt.pause_guidance_at_s &&
                        since < opt.pause_guidance_at_s + opt.pause_guidance_for_s;
    if (paused != was_paused) log->warn(paused ? "fault injection: guidance paused" : "fault injection: guidance resumed");
    was_paused = paused;
    // Fresh guidance on news (20 ms at most) and as a heartbeat (every 250 ms) for the failsafe.
    if (!paused && ((guidance_dirty && now - last_guidance > milliseconds(20)) || now - last_guidance > heartbeat)) {
      publish_guidance(++seq);
      guidance_dirty = false;
      last_guidance = now;
    }
    if (now - last_heard > timeout()) fail("no vehicle heard for " + std::to_string(opt.timeout_s) + " s");
  }
  log->info("every vehicle reached its budget");
  finish(samples);
}

ServerApp::ServerApp(const app::RoleOptions& o, const io::Scenario& s)
    : impl_(std::make_unique<Impl>(o, s)) {}
ServerApp::~ServerApp() = default;

int ServerApp::run() {
  Impl& m = *impl_;
  return app::run_role(m.opt, *m.log, "server", 0, m.participant, [&m]() {
    const auto t0 = std::chrono::steady_clock::now();
    m.run_mission();
    m.log->info("mission finished in {:.3f} s: {} samples, {} fits, {} rejected",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                m.result.samples, m.result.fits, m.result.rejected_samples);
    if (!m.opt.out.empty()) {
      std::filesystem::create_directories(m.opt.out);
      app::write_run_result(m.opt.out + "/result.json", m.result);
    }
    return 0;
  });
}

}  // namespace aquafel::server
