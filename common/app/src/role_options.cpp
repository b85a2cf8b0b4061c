#include "aquafel/app/role_options.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

#include "aquafel/cli/cli.hpp"

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <algorithm>
#include <filesystem>
#include <sstream>

namespace aquafel::app {
namespace {
std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}
}  // namespace

const char* program_name(RoleProgram program) {
  switch (program) {
    case RoleProgram::kServer: return "aquafel-server";
    case RoleProgram::kNode: return "aquafel-node";
    case RoleProgram::kVehicle: return "aquafel-vehicle";
  }
  return "aquafel";
}

cli::Outcome parse_role_options(int argc, const char* const* argv, RoleProgram program,
                                const std::string& description, RoleOptions* out) {
  return parse_role_options(argc, argv, program, description, out, std::cout, std::cerr);
}

cli::Outcome parse_role_options(int argc, const char* const* argv, RoleProgram program,
                                const std::string& description, RoleOptions* out,
                                std::ostream& out_stream, std::ostream& err_stream) {
  RoleOptions o;
  const std::string name = program_name(program);
  CLI::App app(description, name);
  cli::setup(app, 24);
  std::string id_text, interfaces, peers, pause;
  app.add_option("--scenario", o.scenario, "scenario YAML: map, fleet, planner, profile, truth, DDS domain")
      ->required()
      ->type_name("PATH");
  if (program != RoleProgram::kServer) {
    const char* what = program == RoleProgram::kNode
                           ? "the zone index, 0 .. vehicles-1, or \"auto\": claim the next free one from the server"
                           : "this vehicle's id, 0 .. vehicles-1, or \"auto\": claim the next free id from the "
                             "server (scaled containers)";
    app.add_option("--id,--zone", id_text, what)
        ->required()
        ->type_name(program == RoleProgram::kNode ? "K|auto" : "N|auto")
        ->check([](const std::string& v) -> std::string {
          if (v == "auto") return "";
          char* end = nullptr;
          const long n = std::strtol(v.c_str(), &end, 10);
          if (v.empty() || *end || n < 0 || n > 1000000) return "'" + v + "' is not an id >= 0 or auto";
          return "";
        });
  }
  app.add_option("--domain", o.domain, "DDS domain id (default: the scenario's dds.domain)")
      ->check(CLI::Range(0, 232))
      ->type_name("N");
  app.add_option("--transport", o.transport.profile,
                 "localhost (default: UDP on 127.0.0.1 only), shm (shared memory only), udp (UDP on "
                 "--interfaces with unicast --peers, no multicast: containers, namespaces) or xml (--xml "
                 "FILE --xml-profile NAME)")
      ->check(CLI::IsMember(dds::transport_profiles()))
      ->type_name("NAME");
  app.add_option("--interfaces", interfaces, "udp: IPv4 addresses to use")->type_name("A,B");
  app.add_option("--peers", peers, "udp: IPv4 addresses of the other hosts (unicast discovery)")->type_name("A,B");
  app.add_option("--peer-range", o.transport.max_initial_peers_range,
                 "participant ids probed per peer (default 32; 1-2 when each host runs one process)")
      ->check(CLI::Range(1, 1000))
      ->type_name("N");
  app.add_option("--xml", o.transport.xml_file, "xml: Fast DDS XML profiles file")->type_name("FILE");
  app.add_option("--xml-profile", o.transport.xml_profile, "xml: its participant profile")->type_name("NAME");
  app.add_flag("--ros2-names", o.ros2_names,
               "ROS 2 naming: topics rt/aquafel/... and types aquafel_msgs::msg::dds_::..._, so ROS 2 tools "
               "(Fast DDS RMW, same domain) see the fleet; every role of a fleet must agree (default: the "
               "scenario's dds.ros2_names; aquafel-run passes it to every role)");
  app.add_option("--out", o.out, "write this role's results and traffic counters into DIR")->type_name("DIR");
  app.add_option("--pki", o.pki,
                 "DDS Security: the fleet's PKI folder (aquafel-pki init / export); default $AQUAFEL_PKI, "
                 "else /etc/aquafel/pki. Security is on unless the scenario says dds: {security: off} "
                 "(INSECURE: any participant is trusted)")
      ->type_name("DIR");
  app.add_option("--identity", o.identity,
                 "the identity to use from the PKI (default: this role's own, e.g. vehicle/3)")
      ->type_name("NAME");
  app.add_option("--timeout", o.timeout_s, "give up when a peer is silent for S seconds (default 60)")
      ->check(CLI::Range(1e-3, 86400.0))
      ->type_name("S");
  app.add_option("--log-level", o.log_level, "trace, debug, info (default), warn, error, critical, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "warning", "error", "err", "critical", "off"}))
      ->type_name("L");
  if (program == RoleProgram::kVehicle) {
    app.add_option("--position", o.position,
                   "simulated (default: the agent's kinematics) or gpsd[:HOST[:PORT]] (libgps; the map must "
                   "come from a lon/lat outline)")
        ->type_name("SPEC");
    app.add_option("--sensor", o.sensor,
                   "simulated (default: the scenario's ground truth), replay:FILE.csv (a recorded log "
                   "\"time_s,value\", read by mission time), udp:[ADDR:]PORT or serial:DEVICE (an instrument "
                   "writing one \"value\" or \"...,value\" line per reading; the latest is used)")
        ->type_name("SPEC");
    app.add_option("--waypoints", o.waypoints,
                   "none (default), dds (topic \"aquafel/waypoint\": vehicle, seq, x, y, lat, lon, hold), "
                   "udp:HOST:PORT or serial:DEVICE: the next waypoint for an autopilot bridge, one line per "
                   "decision: $AQWPT,<seq>,<lat>,<lon>,<x_cells>,<y_cells> ($AQHLD,... while holding)")
        ->type_name("SPEC");
    app.add_option("--hold-sample", o.hold_sample_s,
                   "failsafe (real time): when the latest guidance is older than the scenario's "
                   "clock.guidance_timeout_s the vehicle holds position and samples every S mission seconds "
                   "(default 10) into its local store (--out DIR/samples.csv, status \"held\"); they are sent "
                   "when guidance returns")
        ->check(CLI::Range(1e-3, 86400.0))
        ->type_name("S");
  }
  if (program == RoleProgram::kServer)
    app.add_option("--pause-guidance", pause,
                   "fault injection (real time, tests): publish no guidance from A to A+D wall seconds after "
                   "the start")
        ->type_name("A:D")
        ->check([](const std::string& v) -> std::string {
          double a = 0, d = 0;
          if (!cli::parse_pair(v, ':', &a, &d)) return "'" + v + "' is not AT:DURATION seconds";
          if (!(a >= 0 && d > 0)) return "'" + v + "': AT must be >= 0 and DURATION > 0 seconds";
          return "";
        });
  const cli::Outcome parsed = cli::parse(app, argc, argv, out_stream, err_stream);
  if (!parsed.proceed) return parsed;
  o.transport_given = app.count("--transport") > 0;
  o.transport.interfaces = split(interfaces);
  o.transport.initial_peers = split(peers);
  if (!id_text.empty()) o.id = id_text == "auto" ? RoleOptions::kAutoId : std::stoi(id_text);
  if (!pause.empty()) cli::parse_pair(pause, ':', &o.pause_guidance_at_s, &o.pause_guidance_for_s);
  if (o.transport_given) {
    const auto problems = dds::validate(o.transport);
    if (!problems.empty()) return cli::usage_error(err_stream, name, "--transport " + o.transport.profile + ": " + problems.front());
  }
  *out = std::move(o);
  return parsed;
}

std::shared_ptr<spdlog::logger> make_logger(const std::string& name, const std::string& level) {
  auto logger = spdlog::stderr_color_mt(name);
  logger->set_level(spdlog::level::from_str(level));
  logger->set_pattern("[%H:%M:%S.%e] [%n] [%^%l%$] %v");
  return logger;
}

dds::TransportOptions role_transport(const RoleOptions& o, const io::Scenario& s) {
  dds::TransportOptions t = o.transport;
  t.announcement_s = s.dds.announcement_s;  // the scenario's, whatever the transport
  t.initial_announcement_s = std::min(t.initial_announcement_s, t.announcement_s);
  t.heartbeat_ms = s.dds.heartbeat_ms;
  t.pace_kbps = s.dds.pace_kbps;
  t.ros2_names = o.ros2_names || s.dds.ros2_names;
  if (o.transport_given) return t;
  t.profile = s.dds.transport;
  if (!s.dds.profiles_file.empty() && t.xml_file.empty()) t.xml_file = s.dds.profiles_file;
  return t;
}

int role_domain(const RoleOptions& o, const io::Scenario& s) {
  return o.domain >= 0 ? o.domain : s.dds.domain;
}

bool role_navsatfix(const RoleOptions& o, const io::Scenario& s) {
  return s.dds.navsatfix.value_or(role_transport(o, s).ros2_names);
}

std::string role_pki_dir(const RoleOptions& o) {
  if (!o.pki.empty()) return o.pki;
  if (const char* e = std::getenv("AQUAFEL_PKI"); e && *e) return e;
  return "/etc/aquafel/pki";
}

namespace {
std::string tag_of(const std::string& identity) {  // "vehicle/2" -> "vehicle-2"
  std::string t = identity;
  const auto slash = t.find('/');
  if (slash != std::string::npos) t[slash] = '-';
  return t;
}
}  // namespace

dds::SecurityOptions role_security(const RoleOptions& o, const io::Scenario& s, const std::string& role, int id,
                                   spdlog::logger* log) {
  if (!s.dds.security) {
    if (log) log->warn("DDS security is OFF (scenario dds.security: off): INSECURE, any participant on domain {} is trusted",
                       role_domain(o, s));
    return {};
  }
  const std::string dir = role_pki_dir(o);
  if (!std::filesystem::is_directory(dir))
    throw std::invalid_argument("DDS security is on, but the PKI folder " + dir +
                                " does not exist: give --pki DIR (made by aquafel-pki init or export), or set "
                                "dds: {security: off} in the scenario (insecure)");
  const std::string tag = o.identity.empty() ? dds::identity_tag(role, id) : tag_of(o.identity);
  if (!std::filesystem::is_directory(dir + "/identities/" + tag))
    throw std::invalid_argument("DDS security: the PKI " + dir + " has no identity " + tag + " (" + dir +
                                "/identities/" + tag + " is missing; aquafel-pki issue " + dir + " " +
                                (o.identity.empty() ? role + (role == "server" ? "" : "/" + std::to_string(id)) : o.identity) +
                                ")");
  dds::SecurityOptions sec = dds::pki_identity(dir, tag);
  const auto problems = dds::check_security(sec);
  if (!problems.empty()) {
    std::string m = "DDS security: ";
    for (std::size_t i = 0; i < problems.size(); ++i) m += (i ? "; " : "") + problems[i];
    throw std::invalid_argument(m);
  }
  if (log) log->info("DDS security on: identity {} of {}, writing in partition '{}'", tag, dir, sec.partition);
  return sec;
}

std::vector<int> pki_role_ids(const RoleOptions& o, const std::string& role) {
  const std::string dir = role_pki_dir(o) + "/identities";
  std::vector<int> ids;
  if (std::filesystem::is_directory(dir))
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      const std::string n = e.path().filename().string();
      if (n.rfind(role + "-", 0) == 0 && n.size() > role.size() + 1 &&
          n.find_first_not_of("0123456789", role.size() + 1) == std::string::npos)
        ids.push_back(std::stoi(n.substr(role.size() + 1)));
    }
  std::sort(ids.begin(), ids.end());
  return ids;
}

}  // namespace aquafel::app
