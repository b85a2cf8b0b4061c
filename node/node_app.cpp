#include "node_app.hpp"

#include <algorithm>
#include <filesystem>

#include "aquafel/app/journal_file.hpp"
#include "aquafel/app/results.hpp"
#include "aquafel/app/role_run.hpp"
#include "aquafel/core/node_role.hpp"
#include "aquafel/dds/bus.hpp"

namespace aquafel::node {

struct NodeApp::Impl {
  app::RoleOptions opt;
  io::Scenario scenario;
  LakeMap map;
  MissionConfig mission;
  std::shared_ptr<spdlog::logger> log;
  int zone;
  dds::Participant participant;
  /// The role's DDS endpoints end with the process (exit_role), not with run(): see exit_role.
  std::unique_ptr<dds::DdsPort> port_;

  Impl(const app::RoleOptions& o, const io::Scenario& s)
      : opt(o),
        scenario(s),
        map(io::scenario_map(s)),
        mission(io::scenario_mission(s, map)),
        log(app::make_logger("node-" + std::to_string(o.id), o.log_level)),
        zone(o.id),
        participant(app::role_domain(o, s), "aquafel-node-" + std::to_string(o.id), app::role_transport(o, s),
                    app::role_security(o, s, "node", o.id, log.get())) {
    if (zone < 0 || zone >= mission.vehicles)
      throw std::invalid_argument("zone " + std::to_string(zone) + " cannot exist with " +
                                  std::to_string(mission.vehicles) + " vehicles (zones 0.." +
                                  std::to_string(mission.vehicles - 1) + ")");
  }

  int run() {
    NodeRoleConfig c;
    c.protocol = app::protocol_config(opt, scenario);
    c.lockstep = scenario.clock.mode != io::ClockMode::kRealTime;
    c.guidance_period_s = app::guidance_period_s(scenario);
    c.boot = app::boot_id();
    std::unique_ptr<app::FileJournal> journal;
    if (!opt.out.empty()) {
      std::filesystem::create_directories(opt.out);
      journal = std::make_unique<app::FileJournal>(opt.out + "/node.journal");
    }
    NodeRole role(map, mission, zone, c, journal.get());
    role.on_log = [this](const std::string& l) { log->info("{}", l); };
    port_ = std::make_unique<dds::DdsPort>(participant, role.address());
    dds::DdsPort& port = *port_;
    log->info("zone node {} ready", zone);
    const std::string failure = run_role(role, port, app::stop_requested);
    if (!opt.out.empty()) app::write_rejections(opt.out + "/rejections.json", role.rejections());
    for (const auto& [why, n] : role.rejections()) log->warn("refused {} message(s) or sample(s): {}", n, why);
    if (!failure.empty()) throw std::runtime_error(failure);
    if (journal && !app::stop_requested()) journal->remove();  // the mission is over
    return 0;
  }
};

NodeApp::NodeApp(const app::RoleOptions& o, const io::Scenario& s) : impl_(std::make_unique<Impl>(o, s)) {}
NodeApp::~NodeApp() = default;

int NodeApp::run() {
  Impl& m = *impl_;
  return app::run_role(m.opt, *m.log, "node", m.zone, m.participant, [&m]() { return m.run(); });
}

}  // namespace aquafel::node
