/// aquafel-run: runs a scenario — the server, zone nodes and vehicles as separate processes over
/// DDS (default) or in one process — and gathers metrics, traffic, figures and logs.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "aquafel/app/journal_file.hpp"
#include "aquafel/app/results.hpp"
#include "aquafel/core/vehicle_role.hpp"
#include "aquafel/io/formats.hpp"
#include "aquafel/io/scenario.hpp"
#include "experiment/report.hpp"
#include "run/collect.hpp"
#include "run/faults.hpp"
#include "run/launcher.hpp"
#include "run/model_report.hpp"
#include "run/netns.hpp"
#include "run/node_starter.hpp"
#include "run/wire_rates.hpp"
#include "run/options.hpp"

namespace {
using namespace aquafel;
double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / double(v.size());
}
}  // namespace

int main(int argc, char** argv) {
  tools::RunOptions opt;
  if (const auto parsed = tools::parse_run_options(argc, argv, &opt, std::cout, std::cerr); !parsed.proceed)
    return parsed.exit_code;
  const std::string& scenario_path = opt.scenario_path;
  const std::string& out = opt.out;
  const bool figures = opt.figures, in_process = opt.in_process, isolate = opt.isolate, collect = opt.collect;
  const int domain = opt.domain;
  const std::string &dds_profile = opt.dds_profile, &capture = opt.capture;
  std::string pki = opt.pki;
  const std::vector<std::string>& fault_texts = opt.fault_texts;
  const bool no_faults = opt.no_faults;
  const double timeout_s = opt.timeout_s;
  try {
    const io::Scenario sc = io::load_scenario(scenario_path);
    for (const auto& w : sc.warnings) std::fprintf(stderr, "aquafel-run: warning: %s\n", w.c_str());
    const LakeMap map = io::scenario_map(sc);
    const std::vector<GroundTruth> truths = io::scenario_truths(sc, map);
    const GroundTruth& truth = truths[0];
    const MissionConfig mission = io::scenario_mission(sc, map);
    std::vector<io::FaultSpec> faults = no_faults ? std::vector<io::FaultSpec>{} : sc.faults;
    for (const auto& t : fault_texts) faults.push_back(io::parse_fault(t, mission.vehicles, mission.federated()));
    if (collect) faults.clear();  // the run happened elsewhere; its supervisor knows its faults
    if (!faults.empty() && in_process)
      throw std::runtime_error("faults need the separate processes (the in-process run has none to kill)");
    namespace fs = std::filesystem;
    fs::create_directories(out);
    const std::string dir = fs::absolute(out).string();
    const auto t0 = std::chrono::steady_clock::now();
    tools::RunRecord rec;
    rec.planner = mission.planner;
    rec.seed = sc.truth_seed.value_or(sc.truth_file_seed.value_or(mission.seed));  // the truth's seed where known
    rec.run_seed = mission.seed;
    nlohmann::json j;
    j["scenario"] = sc.name;
    j["mode"] = in_process ? "in-process" : collect ? "containers" : (isolate ? "distributed-isolated" : "distributed");
    j["processes"] = nlohmann::json::array();
    j["traffic"] = nlohmann::json::object();
    bool ok = true;
    if (in_process) {
      if (sc.clock.mode == io::ClockMode::kRealTime)
        std::fprintf(stderr, "aquafel-run: note: --in-process runs the lock-step clock; the real-time clock needs the processes\n");
      rec.result = simulate(map, truth_pointers(truths), mission);
    } else {
      const std::string scen = fs::absolute(scenario_path).string();
      std::vector<tools::ProcessSpec> specs;
      auto add = [&](const std::string& role, int id) {
        tools::ProcessSpec p;
        p.role = role;
        p.id = id;
        const std::string tag = role + (role == "server" ? "" : "-" + std::to_string(id));
        p.argv = {tools::role_executable("aquafel-" + role), "--scenario", scen, "--out",
                  dir + "/roles/" + tag, "--timeout", std::to_string(std::max(5.0, timeout_s / 2))};
        if (role != "server") p.argv.insert(p.argv.end(), {"--id", std::to_string(id)});
        if (domain >= 0) p.argv.insert(p.argv.end(), {"--domain", std::to_string(domain)});
        if (opt.ros2_names || sc.dds.ros2_names) p.argv.push_back("--ros2-names");
        p.log_path = dir + "/logs/" + tag + ".log";
        specs.push_back(p);
      };
      std::vector<std::string> tags;  ///< the role folders under DIR/roles/
      nlohmann::json wire_rates;      ///< --isolate: per-host rates (WireRates)
      std::vector<std::string> host_roles;  ///< --isolate: the roles on each host ("" = unused)
      std::unique_ptr<tools::IsolatedNetwork> net;
      std::unique_ptr<tools::FaultScript> script;
      if (collect) {
        tags = tools::role_folders(dir);
        ok = tools::collect_containers(dir, tags, j) && ok;
      } else {
        // A folder used before: its role folders hold that run's journals and sample stores,
        // which a new run's roles would resume (a vehicle resends an old journal) or append to
        // (the delivery counted both runs' samples).
        fs::remove_all(dir + "/roles");
        fs::remove_all(dir + "/logs");
        fs::create_directories(dir + "/logs");
        // DDS Security: the given fleet PKI, or a fresh one for this run (OUT/pki).
        nlohmann::json security = {{"enabled", sc.dds.security}};
        if (sc.dds.security) {
          if (pki.empty()) {
            pki = dir + "/pki";
            const auto p0 = std::chrono::steady_clock::now();
            const std::string cmd = tools::role_executable("aquafel-pki") + " init '" + pki + "' --force --vehicles " +
                                    std::to_string(mission.vehicles) + " --nodes " +
                                    std::to_string(mission.federated() ? mission.vehicles : 0) + " > '" + dir +
                                    "/logs/pki.log' 2>&1";
            if (std::system(cmd.c_str()) != 0)
              throw std::runtime_error("aquafel-pki init failed (see " + dir + "/logs/pki.log)");
            security["pki_init_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - p0).count();
            security["pki"] = "fresh for this run: " + pki;
          } else {
            pki = fs::absolute(pki).string();
            security["pki"] = pki;
          }
        } else {
          std::fprintf(stderr, "aquafel-run: DDS security is OFF (scenario dds.security: off): INSECURE\n");
        }
        j["security"] = security;
        // A new run: journals left in DIR by an earlier, unfinished run must not be resumed (a
        // restart within this run, by a scripted fault, does resume).
        if (fs::exists(dir + "/roles"))
          for (const auto& e : fs::recursive_directory_iterator(dir + "/roles"))
            if (e.path().extension() == ".journal" || e.path().filename() == "progress.json") fs::remove(e.path());
        add("server", 0);
        if (mission.federated())
          for (int k = 0; k < mission.vehicles; ++k) {
            add("node", k);
            specs.back().deferred = sc.nodes_at_plan;  // started with the plan, for the zones that exist
          }
        for (int k = 0; k < mission.vehicles; ++k) add("vehicle", k);
        if (sc.dds.security)
          for (auto& sp : specs) sp.argv.insert(sp.argv.end(), {"--pki", pki});
        if (isolate && dds_profile.empty()) {
          net = std::make_unique<tools::IsolatedNetwork>(static_cast<int>(specs.size()));
          // Discovery is a star, as on a radio network: the server knows every host; a vehicle
          // only the server; a zone node the server and its zone's vehicles (started with the
          // plan) or every vehicle (started with the mission). Vehicles never meet each other,
          // nor nodes each other: no announcements, handshakes or matches between them. Both
          // sides of a pair must hear each other's announcement before a secured pair can
          // authenticate, so the side that starts first knows the other too, or announces when
          // the other is due (DdsPort, with the plan). One participant per host: one id probed.
          // A node on a vehicle's host is found by its own announcements (it knows the server
          // and its zone's vehicles), so nobody lists the node hosts it does not use.
          for (std::size_t i = 0; i < specs.size(); ++i) {
            std::string peers;
            for (std::size_t k = 0; k < specs.size(); ++k) {
              if (k == i || (sc.node_on_vehicle && specs[k].role == "node")) continue;
              const bool wanted = specs[i].role == "server" || specs[k].role == "server" ||
                                  (specs[i].role == "node" && specs[k].role == "vehicle");
              if (wanted) peers += (peers.empty() ? "" : ",") + net->host(int(k)).address;
            }
            specs[i].netns = net->host(int(i)).netns;
            if (sc.node_on_vehicle && specs[i].role == "node") continue;  // its host is known with the plan
            specs[i].argv.insert(specs[i].argv.end(), {"--transport", "udp", "--interfaces", net->host(int(i)).address,
                                                       "--peer-range", "1"});
            // A node started with the plan knows the server and its zone's vehicles only.
            if (!specs[i].deferred) specs[i].argv.insert(specs[i].argv.end(), {"--peers", peers});
          }
        } else if (isolate) {
          // The containers' topology: the compose network's subnet, hosts from .2 on, every role
          // with the containers' DDS profile file.
          const std::string xml = fs::absolute(dds_profile).string();
          net = std::make_unique<tools::IsolatedNetwork>(static_cast<int>(specs.size()), "172.28.0", 2);
          for (std::size_t i = 0; i < specs.size(); ++i) {
            specs[i].netns = net->host(int(i)).netns;
            specs[i].argv.insert(specs[i].argv.end(), {"--transport", "xml", "--xml", xml, "--xml-profile",
                                                       "aquafel-container"});
          }
        }
        auto index_of = [&](const Address& a) {
          for (std::size_t i = 0; i < specs.size(); ++i)
            if (specs[i].role == to_string(a.role) && (a.role == RoleKind::kServer || specs[i].id == a.id)) return int(i);
          throw std::runtime_error("no process for " + to_string(a));
        };
        pid_t tcpdump = -1;
        if (!capture.empty() && net) {
          tools::ProcessSpec t;
          t.role = "tcpdump";
          t.argv = {"/usr/bin/tcpdump", "-i", "br0", "-U", "-s", "0", "-w", fs::absolute(capture).string()};
          t.netns = net->switch_netns();
          t.log_path = dir + "/logs/tcpdump.log";
          tcpdump = tools::start_process(t);
          for (int i = 0; i < 100; ++i) {  // until it listens (it says so on stderr)
            if (io::read_file(t.log_path).find("listening on") != std::string::npos) break;
            usleep(20000);
          }
        }
        // Rate limits hold for the whole run, from before the first process starts.
        std::vector<io::FaultSpec> timed;
        for (const auto& f : faults) {
          if (sc.node_on_vehicle && f.kind == io::FaultSpec::Kind::kPartition && f.target.role == RoleKind::kNode)
            throw std::runtime_error("fault " + f.text + ": with topology.placement node-on-vehicle a zone node shares "
                                     "its boat's host; partition that vehicle instead");
          if (f.kind != io::FaultSpec::Kind::kRate) {
            timed.push_back(f);
            continue;
          }
          if (!net) throw std::runtime_error("fault " + f.text + " needs --isolate (tc tbf on the namespaces' links)");
          for (std::size_t i = 0; i < specs.size(); ++i)
            if (specs[i].role == "vehicle") net->shape(int(i), f.rate_kbps);
          j["shaping"] = {{"vehicle_links_kbps", f.rate_kbps}, {"qdisc", "tbf, burst 4500 B, latency 2 s, both ways"}};
          std::fprintf(stderr, "aquafel-run: every vehicle's link shaped to %.0f kbit/s each way\n", f.rate_kbps);
        }
        script = std::make_unique<tools::FaultScript>(timed, index_of, net.get(), dir + "/roles/server/progress.json");
        std::unique_ptr<tools::NodeStarter> nodes;
        for (const auto& sp : specs) host_roles.push_back(sp.role + (sp.role == "server" ? "" : "/" + std::to_string(sp.id)));
        if (mission.federated() && sc.nodes_at_plan) {
          const int first_node = 1;  // specs: server, node 0..V-1, vehicles
          nodes = std::make_unique<tools::NodeStarter>(
              dir + "/roles/server/progress.json", mission.vehicles, [first_node](int k) { return first_node + k; },
              [&](int k, const std::vector<int>& assignment) {
                tools::NodeStarter::Start start;
                if (!net || !dds_profile.empty()) return start;
                std::string peers = net->host(0).address;  // the server
                int boat = -1;                              // node-on-vehicle: its host's spec index
                for (std::size_t i = 0; i < specs.size(); ++i)
                  if (specs[i].role == "vehicle" && specs[i].id < int(assignment.size()) && assignment[specs[i].id] == k) {
                    peers += "," + net->host(int(i)).address;
                    if (boat < 0) boat = int(i);
                  }
                start.args = {"--peers", peers};
                if (!sc.node_on_vehicle) return start;
                if (boat < 0) boat = first_node + mission.vehicles + k % mission.vehicles;  // a zone without vehicles
                // The vehicle's participant holds the host's first participant id: the node
                // takes the next, and its own announcements make it known to the others.
                start.netns = net->host(boat).netns;
                start.args.insert(start.args.begin(), {"--transport", "udp", "--interfaces", net->host(boat).address,
                                                       "--peer-range", "1"});
                host_roles[std::size_t(boat)] += "+node/" + std::to_string(k);
                host_roles[std::size_t(first_node + k)] = "";  // its own host stays empty
                return start;
              },
              sc.protocol.join_interval_s);
        }
        std::unique_ptr<tools::WireRates> rates;
        if (net) rates = std::make_unique<tools::WireRates>(*net, dir + "/roles/server/progress.json");
        const auto procs = tools::run_processes(specs, timeout_s, [&](tools::ProcessControl& c, double t) {
          script->tick(c, t);
          if (nodes) nodes->tick(c, t);
          if (!rates) return;
          rates->tick(t);
          for (int i = 0; i < int(specs.size()); ++i)
            if (c.started(i) && !c.running(i) && !script->killed(i)) rates->mark_first_exit(t);
        });
        if (rates) wire_rates = rates->report();
        if (tcpdump > 0) {
          usleep(200000);  // the last frames
          tools::stop_process(tcpdump);
          j["capture"] = fs::absolute(capture).string();
        }
        j["orphans"] = nlohmann::json::array();
        for (const auto& p : procs) {
          j["processes"].push_back({{"role", p.role}, {"id", p.id}, {"pid", p.pid}, {"exit_code", p.exit_code},
                                    {"restarts", p.restarts}, {"orphan", p.orphan}, {"started", p.started}});
          if (p.orphan) {
            j["orphans"].push_back(p.role + (p.role == "server" ? "" : "/" + std::to_string(p.id)));
            std::fprintf(stderr, "aquafel-run: orphan: %s %d was still running at the timeout\n", p.role.c_str(), p.id);
          }
          const bool expected = script->killed(int(&p - procs.data()));  // a scripted kill
          if (p.exit_code != 0 && !expected) {
            ok = false;
            std::fprintf(stderr, "aquafel-run: %s %d %s (log: %s/logs/)\n", p.role.c_str(), p.id,
                         p.exit_code < 0 ? "was killed at the timeout" : ("exited with " + std::to_string(p.exit_code)).c_str(),
                         dir.c_str());
          }
        }
        for (const auto& sp : specs) tags.push_back(sp.role + (sp.role == "server" ? "" : "-" + std::to_string(sp.id)));
      }
      // Traffic: app payload per topic (as sent), and what crossed the server's link.
      std::map<std::string, std::pair<std::uint64_t, std::uint64_t>> topics;
      std::map<std::string, std::uint64_t> delivered;  ///< payload bytes taken by all readers
      std::uint64_t server_in = 0, server_out = 0;
      for (const auto& tag : tags) {
        const std::string path = dir + "/roles/" + tag + "/traffic.json";
        if (!fs::exists(path)) continue;
        const auto t = nlohmann::json::parse(io::read_file(path));
        for (const auto& [name, c] : t.at("topics").items()) {
          topics[name].first += c.at("sent_messages").get<std::uint64_t>();
          topics[name].second += c.at("sent_bytes").get<std::uint64_t>();
          delivered[name] += c.at("received_bytes").get<std::uint64_t>();
          if (tag == "server") {
            server_in += c.at("received_bytes").get<std::uint64_t>();
            server_out += c.at("sent_bytes").get<std::uint64_t>();
          }
        }
      }
      for (const auto& [name, c] : topics)
        j["traffic"]["topics"][name] = {{"messages", c.first}, {"bytes", c.second}, {"delivered_bytes", delivered[name]}};
      j["traffic"]["server_link"] = {{"in_bytes", server_in}, {"out_bytes", server_out}};
      if (net) {
        for (int i = 0; i < net->size(); ++i) {
          if (host_roles.at(std::size_t(i)).empty()) continue;  // a node's host it left for a vehicle's
          const auto c = net->counters(i);
          nlohmann::json h = {{"tx_bytes", c.first}, {"rx_bytes", c.second}, {"role", host_roles[std::size_t(i)]}};
          if (wire_rates.contains("hosts") && wire_rates["hosts"].contains(net->host(i).name))
            h.update(wire_rates["hosts"][net->host(i).name]);
          j["traffic"]["interfaces"][net->host(i).name] = h;
        }
        if (wire_rates.contains("steady_window_s")) j["traffic"]["steady_window_s"] = wire_rates["steady_window_s"];
        j["traffic"]["leaked_packets"] = net->leaked_packets();
        j["traffic"]["dropped_packets"] = net->dropped_packets();
      }
      const std::string result = dir + "/roles/server/result.json";
      if (!fs::exists(result)) {
        std::fprintf(stderr, "aquafel-run: the mission did not finish (no %s)\n", result.c_str());
        ok = false;
      } else {
        rec.result = app::read_run_result(result);
      }
      // Rates per mission hour: the leading vehicle's distance at the clock's speed (both clocks
      // move the vehicles at speed_mps in mission time).
      if (j["traffic"].contains("interfaces") && !rec.result.distances.empty()) {
        const double lead = *std::max_element(rec.result.distances.begin(), rec.result.distances.end());
        const double mission_s = lead * sc.cell_size_m / sc.clock.speed_mps;
        j["traffic"]["mission_s"] = mission_s;
        if (mission_s > 0)
          for (auto& [name, h] : j["traffic"]["interfaces"].items()) {
            h["tx_bytes_per_mission_hour"] = h["tx_bytes"].get<double>() * 3600.0 / mission_s;
            h["rx_bytes_per_mission_hour"] = h["rx_bytes"].get<double>() * 3600.0 / mission_s;
          }
      }
      // Delivery: what the vehicles' own stores say they took against what the learners kept.
      // A vehicle that did not end its mission (killed, not restarted) keeps its journal: what
      // no learner acknowledged is held there for its next boot, not lost.
      long taken = 0, held = 0;
      for (const auto& tag : tags) {
        if (tag.rfind("vehicle-", 0) != 0) continue;
        long lines = 0;
        const auto store = tools::read_sample_store(dir + "/roles/" + tag + "/samples.csv", &lines);
        taken += lines;
        rec.result.taken.insert(rec.result.taken.end(), store.begin(), store.end());
        const std::string journal = dir + "/roles/" + tag + "/vehicle.journal";
        if (std::filesystem::exists(journal)) held += static_cast<long>(VehicleRole::held_in(app::FileJournal(journal)).size());
      }
      const auto& d = rec.result.delivery;
      j["delivery"] = {{"taken", taken},           {"accepted", d.accepted}, {"rejected", d.rejected},
                       {"duplicates", d.duplicates}, {"held", held},
                       {"lost", std::max(0L, taken - d.accepted - d.rejected - held)}};
      std::vector<tools::FaultScript::FailsafeLog> failsafe;  ///< one per vehicle folder
      for (const auto& tag : tags) {
        if (tag.rfind("vehicle-", 0) != 0) continue;
        tools::FaultScript::FailsafeLog& record = failsafe.emplace_back();
        std::ifstream in(dir + "/roles/" + tag + "/failsafe.csv");
        std::string line;
        for (bool header = true; std::getline(in, line); header = false) {
          const auto comma = line.find(',');
          if (header || comma == std::string::npos) continue;
          try {
            record.push_back({std::stod(line.substr(0, comma)), line.substr(comma + 1) == "hold"});
          } catch (const std::exception&) {
            std::fprintf(stderr, "aquafel-run: %s/failsafe.csv: unreadable line '%s'\n", tag.c_str(), line.c_str());
          }
        }
      }
      j["faults"] = script ? script->report(rec.result, failsafe) : nlohmann::json::array();
      // Guidance older than the failsafe timeout anywhere in the run: each trip of a vehicle.
      long trips = 0;
      for (const auto& record : failsafe)
        for (const auto& event : record) trips += event.second ? 1 : 0;
      j["failsafe_trips"] = trips;
      // Refusals of every role (writer identity, plausibility), by reason.
      std::map<std::string, long> rejections;
      for (const auto& tag : tags)
        for (const auto& [k, n] : app::read_rejections(dir + "/roles/" + tag + "/rejections.json")) rejections[k] += n;
      j["rejections"] = rejections;
      nlohmann::json events = nlohmann::json::array();
      for (const auto& e : rec.result.events)
        events.push_back({{"peer", to_string(e.peer)}, {"what", e.what}, {"last_heard_s", e.last_heard},
                          {"detected_s", e.detected}});
      j["events"] = events;
    }
    rec.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    j["wall_s"] = rec.wall_s;
    j["planner"] = to_string(mission.planner);
    j["profile"] = to_string(mission.profile);
    j["vehicles"] = mission.vehicles;
    if (!rec.result.mean.empty()) {
      app::write_run_result(dir + "/result.json", rec.result);
      rec.metrics = score(map, truth, mission, rec.result);
      j["metrics"] = {{"mse_lake", rec.metrics.mse_lake},
                      {"peak_error", mean(rec.metrics.peak_error)},
                      {"mse_zones", mean(rec.metrics.mse_zones)},
                      {"peak_error_per_zone", rec.metrics.peak_error},
                      {"mse_zones_per_zone", rec.metrics.mse_zones}};
      // Several water parameters: each one's map against its truth (metrics above: the first's).
      if (!mission.gp.parameters.empty()) {
        nlohmann::json pp = nlohmann::json::array();
        for (int k = 0; k < mission.gp.num_parameters(); ++k) {
          const RunMetrics m = score_parameter(map, truths[k], mission, rec.result, k);
          pp.push_back({{"name", mission.gp.parameters[k].name}, {"mse_lake", m.mse_lake},
                        {"peak_error", mean(m.peak_error)}, {"mse_zones", mean(m.mse_zones)},
                        {"peak_error_per_zone", m.peak_error}, {"mse_zones_per_zone", m.mse_zones}});
        }
        j["per_parameter"] = pp;
      }
      if (sc.truth_drift.speed_mps > 0 || !rec.result.zone_drifts.empty()) {
        // Drift in cells per unit of mission clock, as m/s and compass heading at the boats' speed.
        auto as_current = [&](Vec2 v) {
          double heading = std::atan2(v.x, -v.y) * 180.0 / M_PI;
          if (heading < 0) heading += 360.0;
          return nlohmann::json{{"speed_mps", v.norm() * sc.clock.speed_mps}, {"heading_deg", heading}};
        };
        nlohmann::json zones = nlohmann::json::array();
        for (const Vec2& v : rec.result.zone_drifts) zones.push_back(as_current(v));
        std::vector<double> err_mps;
        for (double e : rec.metrics.drift_error) err_mps.push_back(e * sc.clock.speed_mps);
        nlohmann::json evidence = nlohmann::json::array();
        for (const CurrentEvidence& e : rec.result.current_evidence) {
          nlohmann::json one = as_current(e.current);
          one["zone"] = e.zone;
          one["gain"] = e.gain;
          evidence.push_back(one);
        }
        j["drift"] = {{"truth", as_current(truth.drift())}, {"lake", as_current(rec.result.drift)},
                      {"lake_gain", rec.result.drift_gain}, {"evidence", evidence}, {"zones", zones},
                      {"error_mps_per_zone", err_mps}, {"error_mps", mean(err_mps)},
                      {"lake_error_mps", rec.metrics.drift_error_lake * sc.clock.speed_mps},
                      {"map_clock", rec.result.map_clock}, {"end_clock", end_clock(rec.result)}};
      }
      j["samples"] = rec.result.samples;
      j["fits"] = rec.result.fits;
      j["model"] = tools::model_report(rec.result.model);
      j["rejected_samples"] = rec.result.rejected_samples;
      if (figures) {
        fs::create_directories(dir + "/figures");
        // A drifting truth is drawn where it is at the end, the field the map is scored against.
        if (mission.gp.parameters.empty())  // several parameters: one set per parameter below
          tools::write_run_figures(dir + "/figures", "", map, truth.at_clock(end_clock(rec.result)), rec, true);
      }
      tools::write_run_maps(dir + "/maps", map, rec);
      for (int k = 0; k < static_cast<int>(mission.gp.parameters.size()); ++k) {
        // Each parameter's figures (figures/NAME_*.png) and GeoTIFFs (maps/NAME/).
        tools::RunRecord one = rec;
        one.result.mean = parameter_mean(rec.result, k);
        one.result.stddev = parameter_stddev(rec.result, k);
        const std::string name = mission.gp.parameters[k].name;
        if (figures)
          tools::write_run_figures(dir + "/figures", name + "_", map, truths[k].at_clock(end_clock(rec.result)), one, true,
                                   name);
        tools::write_run_maps(dir + "/maps/" + name, map, one);
      }
    }
    j["peak_rss"] = tools::peak_rss_report();
    tools::write_text(dir + "/report.json", j.dump(2) + "\n");
    std::printf("scenario %s: %s, profile %s, %d vehicles, %s (map %s, %d water cells)\n", sc.name.c_str(),
                to_string(mission.planner), to_string(mission.profile), mission.vehicles,
                j["mode"].get<std::string>().c_str(), map.name().c_str(), map.num_water());
    if (!rec.result.mean.empty())
      std::printf("\n| metric | value |\n|---|---|\n| MSE lake | %.6f |\n| peak error (mean over GT zones) | %.6f |\n"
                  "| MSE action zones (mean) | %.6f |\n| samples | %d |\n| wall time [s] | %.3f |\n",
                  rec.metrics.mse_lake, mean(rec.metrics.peak_error), mean(rec.metrics.mse_zones),
                  rec.result.samples, rec.wall_s);
    if (j.contains("per_parameter")) {
      std::printf("\n| parameter | MSE lake | peak error | MSE action zones |\n|---|---|---|---|\n");
      for (const auto& p : j["per_parameter"])
        std::printf("| %s | %.6f | %.6f | %.6f |\n", p["name"].get<std::string>().c_str(), p["mse_lake"].get<double>(),
                    p["peak_error"].get<double>(), p["mse_zones"].get<double>());
    }
    if (j["traffic"].contains("topics")) {
      std::printf("\n| topic | messages | payload bytes written | payload bytes delivered |\n|---|---|---|---|\n");
      std::uint64_t tm = 0, tb = 0;
      for (const auto& [name, c] : j["traffic"]["topics"].items()) {
        std::printf("| %s | %llu | %llu | %llu |\n", name.c_str(), (unsigned long long)c["messages"].get<std::uint64_t>(),
                    (unsigned long long)c["bytes"].get<std::uint64_t>(),
                    (unsigned long long)c["delivered_bytes"].get<std::uint64_t>());
        tm += c["messages"].get<std::uint64_t>();
        tb += c["bytes"].get<std::uint64_t>();
      }
      std::printf("| total | %llu | %llu | |\n", (unsigned long long)tm, (unsigned long long)tb);
      std::printf("\nserver link: %llu bytes in, %llu bytes out\n",
                  (unsigned long long)j["traffic"]["server_link"]["in_bytes"].get<std::uint64_t>(),
                  (unsigned long long)j["traffic"]["server_link"]["out_bytes"].get<std::uint64_t>());
    }
    if (j["traffic"].contains("interfaces")) {
      std::printf("\n| host | role | tx bytes | rx bytes | tx kbit/s | rx kbit/s | steady tx+rx kbit/s | tx+rx MB per mission hour |\n"
                  "|---|---|---|---|---|---|---|---|\n");
      auto num = [](const nlohmann::json& h, const char* k) { return h.contains(k) ? h[k].get<double>() : 0.0; };
      for (const auto& [name, c] : j["traffic"]["interfaces"].items())
        std::printf("| %s | %s | %llu | %llu | %.2f | %.2f | %.2f | %.2f |\n", name.c_str(),
                    c.value("role", std::string()).c_str(), (unsigned long long)c["tx_bytes"].get<std::uint64_t>(),
                    (unsigned long long)c["rx_bytes"].get<std::uint64_t>(), num(c, "tx_kbps"), num(c, "rx_kbps"),
                    num(c, "steady_tx_kbps") + num(c, "steady_rx_kbps"),
                    (num(c, "tx_bytes_per_mission_hour") + num(c, "rx_bytes_per_mission_hour")) / 1e6);
      if (j["traffic"].contains("steady_window_s"))
        std::printf("steady window: %.1f-%.1f s after the start\n", j["traffic"]["steady_window_s"][0].get<double>(),
                    j["traffic"]["steady_window_s"][1].get<double>());
    }
    std::printf("results in %s\n", dir.c_str());
    return ok && !rec.result.mean.empty() ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "aquafel-run: %s\n", e.what());
    return 1;
  }
}
