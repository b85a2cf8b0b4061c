#include "vehicle_app.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>
#include <stdexcept>

#include "aquafel/app/journal_file.hpp"
#include "aquafel/app/results.hpp"
#include "aquafel/app/role_run.hpp"
#include "aquafel/core/simulator.hpp"
#include "aquafel/core/vehicle_role.hpp"
#include "aquafel/dds/bus.hpp"
#include "aquafel/dds/convert.hpp"
#include "aquafel/dds/endpoint.hpp"
#include "aquafel/io/formats.hpp"
#include "onboard.hpp"

namespace aquafel::vehicle {
namespace idl = aquafel_idl;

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

/// The boat's I/O for the role: GPS (or none), the autopilot's waypoints, the replay clock.
class OnboardIo : public VehicleIo {
 public:
  OnboardIo(PositionSource* position, WaypointOutput* waypoints, MissionClock& clock)
      : position_(position), waypoints_(waypoints), clock_(&clock) {}
  bool has_position_source() const override { return position_ != nullptr; }
  std::optional<Vec2> poll_position() override { return position_ ? position_->poll() : std::nullopt; }
  void waypoint(Vec2 c, bool hold) override {
    if (waypoints_) waypoints_->send(c, hold);
  }
  void mission_time(double s) override { clock_->now = s; }

 private:
  PositionSource* position_;
  WaypointOutput* waypoints_;
  MissionClock* clock_;
};

namespace {
// Before the participant: a bad id is the first problem to name.
void check_id(int id, const MissionConfig& mission) {
  if (id < 0 || id >= mission.vehicles)
    throw std::invalid_argument("vehicle id " + std::to_string(id) + " is outside the fleet of " +
                                std::to_string(mission.vehicles) + " (ids 0.." + std::to_string(mission.vehicles - 1) +
                                ")");
}
}  // namespace

struct VehicleApp::Impl {
  app::RoleOptions opt;
  io::Scenario scenario;
  LakeMap map;
  MissionConfig mission;
  std::vector<GroundTruth> truths;  ///< one per water parameter
  std::shared_ptr<spdlog::logger> log;
  WaterKeeper keeper;
  MissionClock clock;
  std::unique_ptr<Sensor> sensor;
  std::unique_ptr<PositionSource> position;
  std::unique_ptr<WaypointOutput> waypoints;
  std::unique_ptr<std::ofstream> store;  ///< every sample taken: the vehicle's local record
  std::set<std::pair<std::uint32_t, std::uint64_t>> stored;  ///< (boot, seq) in the store
  dds::Participant participant;
  int id;
  /// The role's DDS endpoints end with the process (exit_role), not with run(): see exit_role.
  std::unique_ptr<dds::DdsPort> port_;

  Impl(const app::RoleOptions& o, const io::Scenario& s)
      : opt(o),
        scenario(s),
        map(io::scenario_map(s)),
        mission(realtime_mission(io::scenario_mission(s, map), s)),
        truths(io::scenario_truths(s, map)),
        log(app::make_logger("vehicle-" + std::to_string(o.id), o.log_level)),
        keeper(map, mission.projection),
        sensor(make_sensor(o.sensor, truth_pointers(truths), clock, s.sensor_fields)),
        position(make_position_source(o.position, map)),
        waypoints(o.waypoints == "dds" ? nullptr : make_waypoint_output(o.waypoints, map)),
        participant(app::role_domain(o, s), "aquafel-vehicle-" + std::to_string(o.id), app::role_transport(o, s),
                    (check_id(o.id, mission), app::role_security(o, s, "vehicle", o.id, log.get()))),
        id(o.id) {
    if (id < 0 || id >= mission.vehicles)
      throw std::invalid_argument("vehicle id " + std::to_string(id) + " is outside the fleet of " +
                                  std::to_string(mission.vehicles) + " (ids 0.." +
                                  std::to_string(mission.vehicles - 1) + ")");
    if (o.waypoints == "dds") waypoints = std::make_unique<TopicWaypoints>(participant, map, id);
    if (!o.out.empty()) {
      std::filesystem::create_directories(o.out);
      const std::string path = o.out + "/samples.csv";
      const bool fresh = !std::filesystem::exists(path);
      if (!fresh) {  // a restart: what the store already holds, by (boot, seq)
        // A line the killed boot left half written is cut (its sample is in the journal).
        const std::string text = io::read_file(path);
        if (!text.empty() && text.back() != '\n') std::filesystem::resize_file(path, text.rfind('\n') + 1);
        std::ifstream in(path);
        std::string line;
        std::getline(in, line);  // header
        while (std::getline(in, line)) {
          std::stringstream row(line);
          std::string f[4];
          for (auto& x : f) std::getline(row, x, ',');
          try {
            stored.insert({static_cast<std::uint32_t>(std::stoul(f[2])), std::stoull(f[3])});
          } catch (const std::exception&) {
            // not a sample row: the runner's count skips nothing else, so neither does this
          }
        }
      }
      store = std::make_unique<std::ofstream>(path, std::ios::app);  // a restart appends
      if (fresh) {
        // Several water parameters: value is the first one's, the others' follow the clock.
        *store << "mission_s,vehicle,boot,seq,x_cells,y_cells,lat,lon,value,clock,";
        for (std::size_t k = 1; k < mission.gp.parameters.size(); ++k) *store << mission.gp.parameters[k].name << ',';
        *store << "status\n";
      }
    }
  }

  void record(const Sample& smp, double mission_s, bool holding) {
    if (!store) return;
    if (!stored.insert({smp.boot, smp.seq}).second) return;
    double lat = NAN, lon = NAN;
    map.lonlat_from_cells(smp.position, &lon, &lat);
    *store << mission_s << ',' << smp.vehicle << ',' << smp.boot << ',' << smp.seq << ',' << smp.position.x << ','
           << smp.position.y << ',' << std::setprecision(10) << lat << ',' << lon << ','
           << std::setprecision(17) << smp.value << ',' << smp.clock << ',';
    for (double v : smp.extra) *store << v << ',';
    *store << std::setprecision(6) << (holding ? "held" : "sent") << '\n';
    store->flush();
  }

  /// OUT/failsafe.csv: when the failsafe held and when guidance came back (the port's Unix
  /// clock), so the runner can say how soon guidance resumed after a fault.
  void record_failsafe(bool holding, double now) {
    if (opt.out.empty()) return;
    const std::string path = opt.out + "/failsafe.csv";
    const bool fresh = !std::filesystem::exists(path);
    std::ofstream f(path, std::ios::app);
    if (fresh) f << "unix_s,event\n";
    f << std::setprecision(15) << now << ',' << (holding ? "hold" : "resume") << '\n';
  }

  int run() {
    const bool realtime = scenario.clock.mode == io::ClockMode::kRealTime;
    VehicleRoleConfig c;
    c.protocol = app::protocol_config(opt, scenario);
    c.lockstep = !realtime;
    c.time_scale = scenario.clock.time_scale;
    c.speed_mps = scenario.clock.speed_mps;
    c.cell_size_m = map.cell_size_m();
    c.guidance_timeout_s = scenario.clock.guidance_timeout_s;
    c.hold_sample_s = opt.hold_sample_s;
    c.length_scale = mission.gp.length_scale;
    c.lambda = mission.lambda;
    c.zone_memory = mission.zone_memory;
    c.boot = app::boot_id();
    const auto starts = mission_starts(mission, keeper);
    auto agent = std::make_unique<VehicleAgent>(id, starts[id], keeper, vehicle_config(mission, id),
                                                vehicle_seed(mission, id), *sensor);
    OnboardIo io(position.get(), waypoints.get(), clock);
    std::unique_ptr<app::FileJournal> outbox;  // the durable outbox (OUT/vehicle.journal)
    if (!opt.out.empty()) outbox = std::make_unique<app::FileJournal>(opt.out + "/vehicle.journal");
    VehicleRole role(id, std::move(agent), mission.vehicles, mission.federated(), c, &io, outbox.get());
    role.on_log = [this](const std::string& l) { log->info("{}", l); };
    role.on_sample_taken = [this](const Sample& s, double t, bool holding) { record(s, t, holding); };
    role.on_sample_recovered = [this](const Sample& s) { record(s, double(s.tick), false); };
    role.on_failsafe = [this](bool holding, double now) { record_failsafe(holding, now); };
    if (position) log->info("position from {}: waiting for a fix", position->describe());
    dds::PortOptions port_options = app::port_options(scenario);
    port_options.sample_payload_bytes = static_cast<std::size_t>(scenario.sample_payload_bytes);
    port_options.fix_map = app::role_navsatfix(opt, scenario) ? &map : nullptr;
    port_ = std::make_unique<dds::DdsPort>(participant, role.address(), port_options);
    dds::DdsPort& port = *port_;
    log->info("joining mission {} as vehicle {} at ({:.1f}, {:.1f})", scenario.name, id,
              role.agent().state().position.x, role.agent().state().position.y);
    const std::string failure = run_role(role, port, app::stop_requested);
    log->info("{:.1f} km travelled, {} samples taken, {} unacknowledged, failsafe tripped {} times",
              role.agent().state().distance * map.cell_size_m() / 1000, role.taken(), role.unacknowledged(),
              role.failsafe_trips());
    if (!opt.out.empty()) app::write_rejections(opt.out + "/rejections.json", role.rejections());
    for (const auto& [why, n] : role.rejections()) log->warn("refused {} message(s): {}", n, why);
    if (!failure.empty()) throw std::runtime_error(failure);
    if (outbox && role.unacknowledged() == 0 && !app::stop_requested()) outbox->remove();  // all delivered
    return 0;
  }
};

VehicleApp::VehicleApp(const app::RoleOptions& o, const io::Scenario& s) : impl_(std::make_unique<Impl>(o, s)) {}
VehicleApp::~VehicleApp() = default;

int VehicleApp::run() {
  Impl& m = *impl_;
  return app::run_role(m.opt, *m.log, "vehicle", m.id, m.participant, [&m]() { return m.run(); });
}

}  // namespace aquafel::vehicle
