/// aquafel-pki: the fleet's PKI for DDS Security — two CAs (identities, permissions), one identity
/// per role, the signed governance and each identity's signed least-privilege permissions.
/// Drives the openssl command line (EC prime256v1 keys, SHA-256); checks with libcrypto.
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "aquafel/cli/cli.hpp"
#include "aquafel/dds/security.hpp"
#include "aquafel/dds/topics.hpp"

namespace {
namespace fs = std::filesystem;

const char* kDescription = R"(aquafel-pki - the fleet's PKI for DDS Security

init    makes a new fleet in DIR: an identity CA and a separate permissions CA (Fast DDS 2.9.1
        predates the fix of CVE-2023-24010: with one CA a participant could sign its own
        permissions), the signed governance (authentication required, discovery, liveliness
        and data encrypted), and the identities server, node/0..M-1 (default M = N),
        vehicle/0..N-1 and monitor (read-only), each with its signed permissions.
issue   adds (or with --force renews) one identity of an existing fleet, e.g. a new boat:
        aquafel-pki issue DIR vehicle/7
export  copies what one role needs into OUT (the CA certificates, the governance, its own
        identity; no CA key), e.g. for a boat's /etc/aquafel/pki; IDENTITY all: OUT/<identity>
        for each (docker/compose.yaml mounts one per container); with --ros2-enclave as a ROS 2
        security enclave (aquafel-pki export DIR monitor KEYSTORE/enclaves/aquafel_monitor
        --ros2-enclave: ROS 2 tools then read the fleet's topics, README "From ROS 2")
check   checks one identity's files as every role does at start (dates, signatures, subject)

Permissions follow the topic table (common/dds/topics.hpp): each identity publishes the topics
its role writes, in its partition, under both namings (aquafel/x and ROS 2's rt/aquafel/x); a
vehicle also its own fix (aquafel/vehicle_N/fix, default partition); everyone reads aquafel/*.
IDENTITY is server, node/K, vehicle/N or monitor. Certificates and permissions are valid from
now for D days (default 365; CAs --ca-days, default 3650). Layout of DIR:
  ca/identity_ca.pem ca/permissions_ca.pem (and their .key: keep them off the boats)
  governance.xml governance.p7s
  identities/<server|node-K|vehicle-N|monitor>/{cert.pem,key.pem,permissions.xml,permissions.p7s}
Every role takes --pki DIR; aquafel-run makes a fresh fleet under OUT/pki when given none.
Exit status: 0 ok, 1 error (message on stderr), 2 bad usage.)";

// ROS 2's own topics that a ROS 2 node (the monitor's enclave: ros2 topic echo) writes and
// reads: the graph (ros_discovery_info), its log (rosout), parameter events and the parameter
// services (rq/ requests, rr/ replies). None of them is read by a role.
const std::vector<std::string> kRos2NodePublishes = {"ros_discovery_info", "rt/rosout", "rt/parameter_events", "rr/*"};
const std::vector<std::string> kRos2NodeSubscribes = {"ros_discovery_info", "rt/parameter_events", "rq/*"};

void run(const std::vector<std::string>& argv) {
  std::vector<char*> a;
  for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
  a.push_back(nullptr);
  // openssl's chatter ("-----") goes to a temporary file, shown only when the command fails.
  char err_path[] = "/tmp/aquafel-pki-XXXXXX";
  const int err = mkstemp(err_path);
  if (err < 0) throw std::runtime_error(std::string("mkstemp: ") + std::strerror(errno));
  unlink(err_path);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    if (devnull >= 0) dup2(devnull, STDOUT_FILENO);
    dup2(err, STDERR_FILENO);
    execvp(a[0], a.data());
    std::fprintf(stderr, "aquafel-pki: cannot run %s: %s\n", a[0], std::strerror(errno));
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  std::string output;
  char buf[4096];
  lseek(err, 0, SEEK_SET);
  for (ssize_t n; (n = ::read(err, buf, sizeof buf)) > 0;) output.append(buf, static_cast<std::size_t>(n));
  ::close(err);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string cmd;
    for (const auto& s : argv) cmd += (cmd.empty() ? "" : " ") + s;
    throw std::runtime_error("failed: " + cmd + "\n" + output);
  }
}

void write_file(const std::string& path, const std::string& text, mode_t mode = 0644) {
  std::ofstream f(path, std::ios::trunc);
  if (!f) throw std::runtime_error("cannot write " + path);
  f << text;
  f.close();
  ::chmod(path.c_str(), mode);
}

std::string read_file(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read " + path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string utc(std::time_t t) {
  char buf[32];
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

std::string hex(std::uint64_t v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%0*llx", digits, static_cast<unsigned long long>(v));
  return buf;
}

struct Fleet {
  std::string dir;
  std::string org;  ///< O= of every subject: "aquafel fleet <id>"
  std::string cnf() const { return dir + "/ca/openssl.cnf"; }
  std::string ca(const std::string& which, const char* ext) const { return dir + "/ca/" + which + "_ca." + ext; }
};

const char* kOpensslCnf = R"([req]
distinguished_name = dn
prompt = no
[dn]
[ca_ext]
basicConstraints = critical,CA:TRUE
keyUsage = critical,keyCertSign,cRLSign,digitalSignature
subjectKeyIdentifier = hash
[leaf_ext]
basicConstraints = critical,CA:FALSE
keyUsage = critical,digitalSignature,keyAgreement
subjectKeyIdentifier = hash
authorityKeyIdentifier = keyid
)";

std::string subject(const Fleet& f, const std::string& cn) { return "/C=PY/O=" + f.org + "/CN=" + cn; }

void make_ca(const Fleet& f, const std::string& which, int days) {
  run({"openssl", "req", "-x509", "-config", f.cnf(), "-extensions", "ca_ext", "-newkey", "ec", "-pkeyopt",
       "ec_paramgen_curve:prime256v1", "-nodes", "-keyout", f.ca(which, "key"), "-out", f.ca(which, "pem"), "-days",
       std::to_string(days), "-sha256", "-subj", subject(f, "aquafel " + which + " CA")});
  ::chmod(f.ca(which, "key").c_str(), 0600);
}

void sign(const Fleet& f, const std::string& in, const std::string& out) {
  run({"openssl", "smime", "-sign", "-text", "-in", in, "-out", out, "-signer", f.ca("permissions", "pem"), "-inkey",
       f.ca("permissions", "key")});
}

std::string governance_xml() {
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<!-- aquafel fleet governance: only participants with an identity of this fleet join; discovery,
     liveliness and user data are encrypted; every topic needs read and write permission. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>0</min><max>232</max></id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)";
}

/// The writer flag of an identity (aquafel/dds/topics.hpp, writers::) and its vehicle id (or -1).
unsigned writer_flag(const std::string& tag, int* vehicle) {
  namespace w = aquafel::dds::writers;
  *vehicle = -1;
  if (tag == "server") return w::kS;
  if (tag.rfind("node-", 0) == 0) return w::kN;
  if (tag.rfind("vehicle-", 0) == 0) {
    *vehicle = std::stoi(tag.substr(8));
    return w::kV;
  }
  return 0;  // monitor: writes nothing of the fleet's
}

/// One allow rule's publish or subscribe part: the topics, each under both namings (plain and
/// ROS 2's "rt/": one PKI serves both), in `partitions` (none = the default partition only).
void criteria(std::ostringstream& x, const char* kind, const std::vector<std::string>& topics,
              const std::vector<std::string>& partitions) {
  x << "        <" << kind << ">\n          <topics>\n";
  for (const auto& t : topics) x << "            <topic>" << t << "</topic>\n";
  x << "          </topics>\n";
  if (!partitions.empty()) {
    x << "          <partitions>\n";
    for (const auto& p : partitions) x << "            <partition>" << p << "</partition>\n";
    x << "          </partitions>\n";
  }
  x << "        </" << kind << ">\n";
}

std::vector<std::string> both_namings(const std::string& name, int id = -1) {
  return {aquafel::dds::wire_topic_name(name, false, id), aquafel::dds::wire_topic_name(name, true, id)};
}

std::string permissions_xml(const std::string& tag, const std::string& subject_rfc2253, std::time_t from,
                            std::time_t to) {
  // What this identity writes, from the topic table's writers column (least privilege): the
  // fleet's topics in its own partition, the open ones (a vehicle's own fix) in the default one.
  int vehicle = -1;
  const unsigned flag = writer_flag(tag, &vehicle);
  std::vector<std::string> own, open;
  for (const auto& t : aquafel::dds::all_topics()) {
    if (!(t.writers & flag)) continue;
    for (const auto& n : both_namings(t.name, vehicle)) (aquafel::dds::open_partition(t) ? open : own).push_back(n);
  }
  std::ostringstream x;
  x << R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name=")" << tag << R"(">
      <subject_name>)" << subject_rfc2253 << R"(</subject_name>
      <validity>
        <not_before>)" << utc(from) << R"(</not_before>
        <not_after>)" << utc(to) << R"(</not_after>
      </validity>
)";
  auto rule = [&x](const std::function<void()>& body) {
    x << "      <allow_rule>\n        <domains>\n          <id_range><min>0</min><max>232</max></id_range>\n"
         "        </domains>\n";
    body();
    x << "      </allow_rule>\n";
  };
  const std::vector<std::string> everything = both_namings("aquafel/*");
  rule([&] {
    if (!own.empty()) criteria(x, "publish", own, {aquafel::dds::identity_partition(tag)});
    criteria(x, "subscribe", everything, {"*"});
  });
  rule([&] {  // the default partition: open topics (fixes), which a ROS 2 reader matches
    if (!open.empty()) criteria(x, "publish", open, {});
    criteria(x, "subscribe", everything, {});
  });
  if (tag == "monitor")  // a ROS 2 node in the monitor's enclave needs ROS 2's own topics
    rule([&] {
      criteria(x, "publish", kRos2NodePublishes, {});
      // in any partition: its readers read in "*" (ros2/fastdds-localhost.xml), which the
      // pattern "*" grants, as it does the default partition
      criteria(x, "subscribe", kRos2NodeSubscribes, {"*"});
    });
  x << R"(      <default>DENY</default>
    </grant>
  </permissions>
</dds>
)";
  return x.str();
}

// "vehicle/7" -> "vehicle-7"; "server", "monitor"; throws on anything else.
std::string tag_of(const std::string& identity) {
  if (identity == "server" || identity == "monitor") return identity;
  const auto slash = identity.find('/');
  if (slash != std::string::npos) {
    const std::string role = identity.substr(0, slash), n = identity.substr(slash + 1);
    if ((role == "vehicle" || role == "node") && !n.empty() && n.size() < 6 &&
        n.find_first_not_of("0123456789") == std::string::npos)
      return role + "-" + std::to_string(std::stoi(n));
  }
  throw std::invalid_argument("unknown identity '" + identity + "' (server, node/K, vehicle/N or monitor)");
}

Fleet open_fleet(const std::string& dir) {
  Fleet f{fs::absolute(dir).lexically_normal().string(), ""};
  const std::string org = f.dir + "/ca/organization";
  for (const char* p : {"/ca/identity_ca.key", "/ca/permissions_ca.key", "/ca/identity_ca.pem", "/ca/permissions_ca.pem"})
    if (!fs::exists(f.dir + p))
      throw std::runtime_error(f.dir + p + " is missing: " + f.dir + " is not a fleet made by aquafel-pki init (or its CA keys are elsewhere)");
  f.org = read_file(org);
  while (!f.org.empty() && f.org.back() == '\n') f.org.pop_back();
  if (!fs::exists(f.cnf())) write_file(f.cnf(), kOpensslCnf);
  return f;
}

void issue(const Fleet& f, const std::string& tag, int days, bool force) {
  const std::string d = f.dir + "/identities/" + tag;
  if (fs::exists(d + "/cert.pem") && !force)
    throw std::runtime_error(d + " exists already (--force renews it)");
  fs::create_directories(d);
  ::chmod(d.c_str(), 0700);
  const std::time_t now = std::time(nullptr);
  const std::uint64_t serial = std::random_device{}() * 4294967296ull + std::random_device{}();
  run({"openssl", "req", "-x509", "-config", f.cnf(), "-extensions", "leaf_ext", "-CA", f.ca("identity", "pem"),
       "-CAkey", f.ca("identity", "key"), "-set_serial", "0x" + hex(serial, 16), "-newkey", "ec", "-pkeyopt",
       "ec_paramgen_curve:prime256v1", "-nodes", "-keyout", d + "/key.pem", "-out", d + "/cert.pem", "-days",
       std::to_string(days), "-sha256", "-subj", subject(f, tag)});
  ::chmod((d + "/key.pem").c_str(), 0600);
  const std::string subj = aquafel::dds::certificate_subject(d + "/cert.pem");
  write_file(d + "/permissions.xml", permissions_xml(tag, subj, now - 60, now + std::time_t(days) * 86400));
  sign(f, d + "/permissions.xml", d + "/permissions.p7s");
}

int check(const std::string& dir, const std::string& tag) {
  const auto problems = aquafel::dds::check_security(aquafel::dds::pki_identity(dir, tag));
  for (const auto& p : problems) std::fprintf(stderr, "aquafel-pki: %s\n", p.c_str());
  if (problems.empty()) std::printf("%s: ok (%s)\n", tag.c_str(), aquafel::dds::certificate_subject(
                                                                       aquafel::dds::pki_identity(dir, tag).certificate).c_str());
  return problems.empty() ? 0 : 1;
}

}  // namespace

// What one identity needs, copied into OUT in the fleet's layout (no CA key), then checked.
int export_identity(const std::string& dir, const std::string& tag, const std::string& out) {
  fs::create_directories(out + "/ca");
  fs::create_directories(out + "/identities/" + tag);
  ::chmod(out.c_str(), 0700);
  ::chmod((out + "/identities/" + tag).c_str(), 0700);
  const auto opt = fs::copy_options::overwrite_existing;
  for (const char* p : {"/ca/identity_ca.pem", "/ca/permissions_ca.pem", "/governance.p7s"})
    fs::copy_file(dir + p, out + p, opt);
  for (const char* p : {"/cert.pem", "/key.pem", "/permissions.p7s"})
    fs::copy_file(dir + "/identities/" + tag + p, out + "/identities/" + tag + p, opt);
  ::chmod((out + "/identities/" + tag + "/key.pem").c_str(), 0600);
  return check(out, tag);
}

int main(int argc, char** argv) {
  int vehicles = -1, nodes = -1, days = 365, ca_days = 3650;
  bool force = false;
  std::string dir_arg, identity, out_arg;
  CLI::App app(kDescription, "aquafel-pki");
  aquafel::cli::setup(app, 30);
  app.require_subcommand(1);
  app.footer("Exit status: 0 ok, 1 error (message on stderr), 2 bad usage.");
  auto counts = [&](CLI::App* sub, bool with_fleet) {
    if (with_fleet) {
      sub->add_option("--vehicles", vehicles, "vehicle identities vehicle/0..N-1")->required()->check(CLI::Range(1, 100000))->type_name("N");
      sub->add_option("--nodes", nodes, "zone-node identities node/0..M-1 (default M = N)")->check(CLI::Range(0, 100000))->type_name("M");
      sub->add_option("--ca-days", ca_days, "validity of the CAs (default 3650)")->check(CLI::Range(1, 100000))->type_name("D");
    }
    sub->add_option("--days", days, "validity of certificates and permissions (default 365)")->check(CLI::Range(1, 100000))->type_name("D");
    sub->add_flag("--force", force, with_fleet ? "replace a fleet already in DIR" : "renew an existing identity");
  };
  CLI::App* init = app.add_subcommand("init", "make a new fleet in DIR");
  init->add_option("DIR", dir_arg, "the fleet's folder")->required();
  counts(init, true);
  CLI::App* issue_cmd = app.add_subcommand("issue", "add (or with --force renew) one identity of an existing fleet");
  issue_cmd->add_option("DIR", dir_arg, "the fleet's folder")->required();
  issue_cmd->add_option("IDENTITY", identity, "server, node/K, vehicle/N or monitor")->required();
  counts(issue_cmd, false);
  CLI::App* export_cmd = app.add_subcommand("export", "copy what one role needs into OUT (no CA key)");
  export_cmd->add_option("DIR", dir_arg, "the fleet's folder")->required();
  export_cmd->add_option("IDENTITY", identity, "server, node/K, vehicle/N, monitor, or all (OUT/<identity> each)")->required();
  export_cmd->add_option("OUT", out_arg, "the folder to fill")->required();
  bool ros2_enclave = false;
  export_cmd->add_flag("--ros2-enclave", ros2_enclave,
                       "fill OUT as a ROS 2 security enclave instead (KEYSTORE/enclaves/NAME: "
                       "identity_ca.cert.pem, cert.pem, key.pem, permissions_ca.cert.pem, governance.p7s, "
                       "permissions.p7s), e.g. of the monitor, for ros2 topic echo on a secured fleet");
  CLI::App* check_cmd = app.add_subcommand("check", "check one identity's files as every role does at start");
  check_cmd->add_option("DIR", dir_arg, "the fleet's folder")->required();
  check_cmd->add_option("IDENTITY", identity, "server, node/K, vehicle/N or monitor")->required();
  if (const auto parsed = aquafel::cli::parse(app, argc, argv, std::cout, std::cerr); !parsed.proceed)
    return parsed.exit_code;
  if (ca_days < days) return aquafel::cli::usage_error(std::cerr, "aquafel-pki", "--ca-days must be >= --days").exit_code;
  std::vector<std::string> pos;
  if (*init) pos = {"init", dir_arg};
  else if (*issue_cmd) pos = {"issue", dir_arg, identity};
  else if (*export_cmd) pos = {"export", dir_arg, identity, out_arg};
  else pos = {"check", dir_arg, identity};
  try {
    const std::string cmd = pos[0];
    if (cmd == "init") {
      if (nodes < 0) nodes = vehicles;
      const std::string dir = fs::absolute(pos[1]).lexically_normal().string();
      if (fs::exists(dir + "/ca/identity_ca.pem") && !force)
        throw std::runtime_error(dir + " holds a fleet already (--force makes a new one, and every identity of the old one stops working)");
      fs::create_directories(dir + "/ca");
      ::chmod((dir + "/ca").c_str(), 0700);
      std::random_device rd;
      Fleet f{dir, "aquafel fleet " + hex((std::uint64_t(rd()) << 16) ^ rd(), 8)};
      write_file(dir + "/ca/organization", f.org + "\n");
      write_file(f.cnf(), kOpensslCnf);
      make_ca(f, "identity", ca_days);
      make_ca(f, "permissions", ca_days);
      write_file(dir + "/governance.xml", governance_xml());
      sign(f, dir + "/governance.xml", dir + "/governance.p7s");
      std::vector<std::string> tags = {"server", "monitor"};
      for (int k = 0; k < nodes; ++k) tags.push_back("node-" + std::to_string(k));
      for (int k = 0; k < vehicles; ++k) tags.push_back("vehicle-" + std::to_string(k));
      // Four identities at a time (each is two openssl runs).
      std::vector<std::string> errors(tags.size());
      for (std::size_t first = 0; first < tags.size(); first += 4) {
        std::vector<std::thread> batch;
        for (std::size_t i = first; i < std::min(tags.size(), first + 4); ++i)
          batch.emplace_back([&, i] {
            try {
              issue(f, tags[i], days, true);
            } catch (const std::exception& e) {
              errors[i] = e.what();
            }
          });
        for (auto& t : batch) t.join();
      }
      for (const auto& e : errors)
        if (!e.empty()) throw std::runtime_error(e);
      std::printf("fleet '%s' in %s: %zu identities (server, monitor, %d nodes, %d vehicles), valid %d days\n",
                  f.org.c_str(), dir.c_str(), tags.size(), nodes, vehicles, days);
      return 0;
    } else if (cmd == "issue") {
      const Fleet f = open_fleet(pos[1]);
      const std::string tag = tag_of(pos[2]);
      issue(f, tag, days, force);
      std::printf("%s: %s/identities/%s (valid %d days)\n", tag.c_str(), f.dir.c_str(), tag.c_str(), days);
      return check(f.dir, tag);
    } else if (cmd == "export" && ros2_enclave) {
      // rmw_fastrtps reads these six names from the enclave folder (ROS 2 Humble and later).
      const std::string dir = fs::absolute(pos[1]).lexically_normal().string(), tag = tag_of(pos[2]), out = pos[3];
      const std::string id = dir + "/identities/" + tag;
      fs::create_directories(out);
      ::chmod(out.c_str(), 0700);
      const auto opt = fs::copy_options::overwrite_existing;
      const std::vector<std::pair<std::string, std::string>> files = {
          {dir + "/ca/identity_ca.pem", "identity_ca.cert.pem"}, {dir + "/ca/permissions_ca.pem", "permissions_ca.cert.pem"},
          {dir + "/governance.p7s", "governance.p7s"},           {id + "/cert.pem", "cert.pem"},
          {id + "/key.pem", "key.pem"},                          {id + "/permissions.p7s", "permissions.p7s"}};
      for (const auto& [from, name] : files) fs::copy_file(from, out + "/" + name, opt);
      ::chmod((out + "/key.pem").c_str(), 0600);
      std::printf("%s: ROS 2 enclave in %s\n", tag.c_str(), out.c_str());
      return check(dir, tag);
    } else if (cmd == "export" && pos[2] == "all") {
      // One export per identity, OUT/<tag>: what each container or boat gets (compose mounts
      // OUT/<tag> as that service's secret), so none holds another's key or a CA key.
      const Fleet f = open_fleet(pos[1]);
      std::vector<std::string> tags;
      for (const auto& e : fs::directory_iterator(f.dir + "/identities"))
        if (e.is_directory()) tags.push_back(e.path().filename().string());
      std::sort(tags.begin(), tags.end());
      for (const auto& tag : tags) {
        if (const int rc = export_identity(f.dir, tag, pos[3] + "/" + tag); rc != 0) return rc;
      }
      std::printf("%zu identities exported to %s/<identity>\n", tags.size(), pos[3].c_str());
      return 0;
    } else if (cmd == "export") {
      return export_identity(open_fleet(pos[1]).dir, tag_of(pos[2]), pos[3]);
    } else if (cmd == "check") {
      return check(pos[1], tag_of(pos[2]));
    }
    return aquafel::cli::usage_error(std::cerr, "aquafel-pki", "unknown command '" + cmd + "'").exit_code;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "aquafel-pki: %s\n", e.what());
    return 1;
  }
}
