#include "aquafel/app/role_options.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

#include <cstdio>
#include <cstdlib>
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

const char* common_options_help() {
  return R"(  --scenario PATH      scenario YAML (required): map, fleet, planner, profile, truth, DDS domain
  --domain N           DDS domain id (default: the scenario's dds.domain)
  --transport NAME     localhost (default: UDP on 127.0.0.1 only), shm (shared memory only),
                       udp (UDP on --interfaces with unicast --peers, no multicast: containers,
                       namespaces) or xml (--xml FILE --xml-profile NAME)
  --interfaces A,B     udp: IPv4 addresses to use
  --peers A,B          udp: IPv4 addresses of the other hosts (unicast discovery)
  --peer-range N       participant ids probed per peer (default 32; 1-2 when each host runs one process)
  --xml FILE           xml: Fast DDS XML profiles file;  --xml-profile NAME: its participant profile
  --out DIR            write this role's results and traffic counters into DIR
  --pki DIR            DDS Security: the fleet's PKI folder (aquafel-pki init / export); default
                       $AQUAFEL_PKI, else /etc/aquafel/pki. Security is on unless the scenario
                       says dds: {security: off} (INSECURE: any participant is trusted)
  --identity NAME      the identity to use from the PKI (default: this role's own, e.g. vehicle/3)
  --timeout S          give up when a peer is silent for S seconds (default 60)
  --log-level L        trace, debug, info (default), warn, error
  -h, --help           this text
)";
}

RoleOptions parse_role_options(int argc, char** argv, const char* program, const char* help,
                               bool needs_id) {
  RoleOptions o;
  auto fail = [&](const std::string& m) {
    std::fprintf(stderr, "%s: %s (see --help)\n", program, m.c_str());
    std::exit(2);
  };
  auto value = [&](int& i) -> std::string {
    if (i + 1 >= argc) fail(std::string(argv[i]) + " needs a value");
    return argv[++i];
  };
  auto integer = [&](int& i) {
    const std::string s = value(i);
    char* end = nullptr;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (s.empty() || *end) fail(std::string(argv[i - 1]) + ": '" + s + "' is not an integer");
    return static_cast<int>(v);
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      std::fputs(help, stdout);
      std::fputs(common_options_help(), stdout);
      std::exit(0);
    } else if (a == "--scenario") o.scenario = value(i);
    else if (a == "--id" || a == "--zone") {
      if (i + 1 < argc && std::string(argv[i + 1]) == "auto") {
        o.id = RoleOptions::kAutoId;
        ++i;
      } else {
        o.id = integer(i);
      }
    }
    else if (a == "--domain") o.domain = integer(i);
    else if (a == "--transport") {
      o.transport.profile = value(i);
      o.transport_given = true;
    } else if (a == "--interfaces") o.transport.interfaces = split(value(i));
    else if (a == "--peers") o.transport.initial_peers = split(value(i));
    else if (a == "--peer-range") {
      o.transport.max_initial_peers_range = integer(i);
      if (o.transport.max_initial_peers_range < 1) fail("--peer-range must be >= 1");
    } else if (a == "--xml") o.transport.xml_file = value(i);
    else if (a == "--position") o.position = value(i);
    else if (a == "--sensor") o.sensor = value(i);
    else if (a == "--waypoints") o.waypoints = value(i);
    else if (a == "--hold-sample") o.hold_sample_s = std::strtod(value(i).c_str(), nullptr);
    else if (a == "--pause-guidance") {
      const std::string v = value(i);
      const auto c = v.find(':');
      if (c == std::string::npos) fail("--pause-guidance needs AT:DURATION seconds");
      o.pause_guidance_at_s = std::strtod(v.substr(0, c).c_str(), nullptr);
      o.pause_guidance_for_s = std::strtod(v.substr(c + 1).c_str(), nullptr);
    }
    else if (a == "--xml-profile") o.transport.xml_profile = value(i);
    else if (a == "--out") o.out = value(i);
    else if (a == "--pki") o.pki = value(i);
    else if (a == "--identity") o.identity = value(i);
    else if (a == "--log-level") o.log_level = value(i);
    else if (a == "--timeout") {
      const std::string s = value(i);
      o.timeout_s = std::strtod(s.c_str(), nullptr);
      if (!(o.timeout_s > 0)) fail("--timeout must be > 0 seconds");
    } else fail("unknown option '" + a + "'");
  }
  if (o.scenario.empty()) fail("--scenario PATH is required");
  if (needs_id && o.id < 0 && o.id != RoleOptions::kAutoId) fail("--id N (0-based) or --id auto is required");
  if (o.domain > 232) fail("--domain must be in 0..232");
  if (o.transport_given) {
    const auto problems = dds::validate(o.transport);
    if (!problems.empty()) fail(problems.front());
  }
  if (spdlog::level::from_str(o.log_level) == spdlog::level::off && o.log_level != "off")
    fail("unknown --log-level '" + o.log_level + "'");
  return o;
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
  if (o.transport_given) return t;
  t.profile = s.dds.transport;
  if (!s.dds.profiles_file.empty() && t.xml_file.empty()) t.xml_file = s.dds.profiles_file;
  return t;
}

int role_domain(const RoleOptions& o, const io::Scenario& s) {
  return o.domain >= 0 ? o.domain : s.dds.domain;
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
