#pragma once
/// The command line shared by aquafel-server, aquafel-node and aquafel-vehicle, parsed into a
/// plain struct; logging setup.
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "aquafel/cli/outcome.hpp"
#include "aquafel/dds/security.hpp"
#include "aquafel/dds/transport.hpp"
#include "aquafel/io/scenario.hpp"

namespace aquafel::app {

struct RoleOptions {
  std::string scenario;         ///< scenario YAML (required)
  static constexpr int kAutoId = -2;
  int id = -1;                  ///< vehicle id / zone index (vehicle, node); kAutoId = claim one
  int domain = -1;              ///< DDS domain; -1 = the scenario's dds.domain
  dds::TransportOptions transport;
  bool transport_given = false;
  bool ros2_names = false;      ///< --ros2-names: ROS 2 topic and type names (or the scenario's dds.ros2_names)
  std::string out;              ///< folder for this role's result and traffic files ("" = none)
  std::string pki;              ///< PKI folder (aquafel-pki); "" = $AQUAFEL_PKI, else /etc/aquafel/pki
  std::string identity;         ///< identity in the PKI ("" = the role's own: server, node/K, vehicle/N)
  std::string log_level = "info";
  double timeout_s = 60.0;      ///< bound on every wait for a peer (lock-step)
  // Vehicle onboard interfaces (vehicle/onboard.hpp).
  std::string position = "simulated";
  std::string sensor = "simulated";
  std::string waypoints = "none";
  double hold_sample_s = 10.0;  ///< failsafe: sampling period while holding (mission s)
  // Fault injection for tests (server, real time): no guidance from A to A + D wall seconds.
  double pause_guidance_at_s = -1.0, pause_guidance_for_s = 0.0;
};

/// Which executable parses: the role-specific options (--id, the vehicle's onboard interfaces,
/// the server's fault injection) exist only where they mean something.
enum class RoleProgram { kServer, kNode, kVehicle };

/// Parses argv (CLI11: typed, range-checked values, generated help) into `out`. --help prints
/// `description` and the options to `out_stream` and gives exit 0; bad usage prints the problem,
/// naming the option, to `err_stream` and gives exit 2. Never exits the process.
cli::Outcome parse_role_options(int argc, const char* const* argv, RoleProgram program,
                                const std::string& description, RoleOptions* out,
                                std::ostream& out_stream, std::ostream& err_stream);
/// The same on std::cout / std::cerr.
cli::Outcome parse_role_options(int argc, const char* const* argv, RoleProgram program,
                                const std::string& description, RoleOptions* out);
/// "aquafel-server", "aquafel-node", "aquafel-vehicle".
const char* program_name(RoleProgram program);

/// A logger named after the role ("server", "node-1", "vehicle-3") at the given level.
std::shared_ptr<spdlog::logger> make_logger(const std::string& name, const std::string& level);

/// Transport of the role: the command line's, else the scenario's dds.transport.
dds::TransportOptions role_transport(const RoleOptions& o, const io::Scenario& s);
int role_domain(const RoleOptions& o, const io::Scenario& s);
/// The vehicle publishes NavSatFix fixes: the scenario's dds.navsatfix, else as ROS 2 naming.
bool role_navsatfix(const RoleOptions& o, const io::Scenario& s);

/// The PKI folder of the role: --pki, else $AQUAFEL_PKI, else /etc/aquafel/pki.
std::string role_pki_dir(const RoleOptions& o);
/// DDS Security of role `role` ("server", "node", "vehicle") with id `id`: its identity in the
/// PKI folder (--identity overrides it, e.g. vehicle/2), or disabled when the scenario says
/// dds: {security: off} (logged as insecure). Throws std::invalid_argument when security is on
/// and the PKI is missing or unusable, naming the file and why.
dds::SecurityOptions role_security(const RoleOptions& o, const io::Scenario& s, const std::string& role, int id,
                                   spdlog::logger* log = nullptr);
/// The ids of the identities of `role` ("vehicle", "node") in the PKI folder, ascending. With
/// `--id auto` and security on, a PKI holding exactly one (a boat's /etc/aquafel/pki) gives the
/// id; with several (a fleet PKI mounted into scaled containers) the id is claimed from the server.
std::vector<int> pki_role_ids(const RoleOptions& o, const std::string& role);

}  // namespace aquafel::app
