#include "server_app.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "aquafel/app/id_claim.hpp"
#include "aquafel/app/journal_file.hpp"
#include "aquafel/app/results.hpp"
#include "aquafel/app/role_run.hpp"
#include "aquafel/core/server_role.hpp"
#include "aquafel/dds/bus.hpp"
#include "aquafel/dds/convert.hpp"
#include "aquafel/dds/endpoint.hpp"

namespace aquafel::server {

struct ServerApp::Impl {
  app::RoleOptions opt;
  io::Scenario scenario;
  LakeMap map;
  MissionConfig mission;
  std::shared_ptr<spdlog::logger> log;
  dds::Participant participant;
  /// The role's DDS endpoints end with the process (exit_role), not with run(): see exit_role.
  std::unique_ptr<dds::Writer<aquafel_idl::Mission>> announce_;
  std::unique_ptr<dds::DdsPort> port_;
  std::unique_ptr<app::IdBroker> broker_;

  Impl(const app::RoleOptions& o, const io::Scenario& s)
      : opt(o),
        scenario(s),
        map(io::scenario_map(s)),
        mission(io::scenario_mission(s, map)),
        log(app::make_logger("server", o.log_level)),
        participant(app::role_domain(o, s), "aquafel-server", app::role_transport(o, s),
                    app::role_security(o, s, "server", 0, log.get())) {}

  bool realtime() const { return scenario.clock.mode == io::ClockMode::kRealTime; }

  int run() {
    const auto t0 = std::chrono::steady_clock::now();
    // The announcement for monitors and late joiners (transient local).
    announce_ = std::make_unique<dds::Writer<aquafel_idl::Mission>>(participant);
    dds::Writer<aquafel_idl::Mission>& announce = *announce_;
    dds::MissionInfo info;
    info.scenario = scenario.name;
    info.map = map.name();
    info.width = map.width();
    info.height = map.height();
    info.vehicles = mission.vehicles;
    info.planner = mission.planner;
    info.profile = mission.profile;
    info.seed = mission.seed;
    info.lockstep = !realtime();
    announce.write(dds::to_idl(info));

    ServerRoleConfig c;
    c.protocol = app::protocol_config(opt, scenario);
    c.lockstep = !realtime();
    c.guidance_period_s = app::guidance_period_s(scenario);
    c.boot = app::boot_id();
    std::unique_ptr<app::FileJournal> journal;
    if (!opt.out.empty()) {
      std::filesystem::create_directories(opt.out);
      journal = std::make_unique<app::FileJournal>(opt.out + "/server.journal");
      if (!journal->records().empty())
        log->warn("journal {} holds {} records: resuming the mission", journal->path(), journal->records().size());
    }
    ServerRole role(map, mission, c, journal.get());
    role.on_log = [this](const std::string& l) { log->info("{}", l); };
    log->info("mission {}: {} vehicles, {} zone nodes, planner {}, profile {}, {}", scenario.name, mission.vehicles,
              mission.federated() ? mission.vehicles : 0, to_string(mission.planner), to_string(mission.profile),
              realtime() ? "real time" : "lock-step");

    port_ = std::make_unique<dds::DdsPort>(participant, role.address(), app::port_options(scenario));
    dds::DdsPort& port = *port_;
    const double start = port.now();
    if (opt.pause_guidance_at_s >= 0) {  // fault injection for tests: no guidance for a while
      port.drop_outgoing = [this, &port, start](const Message& m) {
        const double t = port.now() - start;
        return std::holds_alternative<GuidanceMsg>(m) && t >= opt.pause_guidance_at_s &&
               t < opt.pause_guidance_at_s + opt.pause_guidance_for_s;
      };
    }
    broker_ = std::make_unique<app::IdBroker>(participant, mission.vehicles, mission.federated() ? mission.vehicles : 0);
    app::IdBroker& broker = *broker_;
    // Progress for supervisors (aquafel-run's faults at a fraction of the mission).
    double last_progress = -1.0, progress_at = 0.0;
    bool plan_written = false;
    auto progress = [&]() {
      const auto& d = role.mission().distances();
      const double f = *std::max_element(d.begin(), d.end()) / mission.total_distance;
      // With the plan: which zones exist and who exploits them (the runner starts their nodes
      // then, and the mission waits for them: the plan is written at once).
      const bool plan = role.mission().phase() != Phase::kExploration;
      if (opt.out.empty() || ((f == last_progress || port.now() - progress_at < 0.05) && plan == plan_written)) return;
      last_progress = f;
      progress_at = port.now();
      plan_written = plan;
      const ZonePlan& zp = role.mission().zone_plan();
      app::write_progress(opt.out + "/progress.json", f, role.tick(), plan ? &zp.assignment : nullptr,
                          plan ? zp.zones.size() : 0);
    };
    const std::string failure = run_role(role, port, app::stop_requested, [&]() {
      broker.serve();
      progress();
    });
    if (!opt.out.empty()) app::write_rejections(opt.out + "/rejections.json", role.rejections());
    for (const auto& [why, n] : role.rejections()) log->warn("refused {} message(s) or sample(s): {}", n, why);
    if (!failure.empty()) throw std::runtime_error(failure);
    const RunResult& r = role.result();
    if (r.mean.empty()) {
      log->warn("stopped before the mission ended: the journal keeps it for a restart");
      return 0;
    }
    log->info("mission finished in {:.3f} s: {} samples, {} fits, {} rejected, {} duplicates, {} faults seen",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), r.samples, r.fits,
              r.rejected_samples, r.delivery.duplicates, r.events.size());
    if (const std::string steps = role.step_summary(); !steps.empty()) log->info("{}", steps);
    if (!opt.out.empty()) {
      app::write_run_result(opt.out + "/result.json", r);
      if (journal) journal->remove();  // nothing to resume
    }
    return 0;
  }
};

ServerApp::ServerApp(const app::RoleOptions& o, const io::Scenario& s) : impl_(std::make_unique<Impl>(o, s)) {}
ServerApp::~ServerApp() = default;

int ServerApp::run() {
  Impl& m = *impl_;
  return app::run_role(m.opt, *m.log, "server", 0, m.participant, [&m]() { return m.run(); });
}

}  // namespace aquafel::server
