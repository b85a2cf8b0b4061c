#include "aquafel/core/protocol.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace aquafel {

const char* to_string(RoleKind r) {
  switch (r) {
    case RoleKind::kServer: return "server";
    case RoleKind::kNode: return "node";
    case RoleKind::kVehicle: return "vehicle";
  }
  return "?";
}

std::string to_string(const Address& a) {
  if (a.role == RoleKind::kServer) return "server";
  return std::string(to_string(a.role)) + "/" + std::to_string(a.id);
}

bool parse_address(const std::string& s, Address* out) {
  if (s == "server") {
    *out = {RoleKind::kServer, 0};
    return true;
  }
  const auto slash = s.find('/');
  if (slash == std::string::npos) return false;
  const std::string role = s.substr(0, slash), id = s.substr(slash + 1);
  if (id.empty() || id.size() > 6 || id.find_first_not_of("0123456789") != std::string::npos) return false;
  if (role == "vehicle") *out = {RoleKind::kVehicle, std::atoi(id.c_str())};
  else if (role == "node") *out = {RoleKind::kNode, std::atoi(id.c_str())};
  else return false;
  return true;
}

const char* to_string(CommandKind kind) {
  switch (kind) {
    case CommandKind::kMove: return "MOVE";
    case CommandKind::kSample: return "SAMPLE";
    case CommandKind::kSwitch: return "SWITCH";
    case CommandKind::kFinish: return "FINISH";
    case CommandKind::kShutdown: return "SHUTDOWN";
  }
  return "?";
}

bool awaits(const Command& c, const Address& who) {
  if (c.attempt <= 0) return true;
  const auto& ids = who.role == RoleKind::kNode ? c.awaited_nodes : c.awaited_vehicles;
  return std::find(ids.begin(), ids.end(), who.id) != ids.end();
}

const char* message_name(const Message& m) {
  static const char* const kNames[] = {"command", "hello", "welcome", "heartbeat", "vehicle_state",
                                       "sample", "sample_ack", "guidance", "fit_report", "zone_plan",
                                       "exploration_data", "model", "bye"};
  static_assert(sizeof(kNames) / sizeof(kNames[0]) == std::variant_size_v<Message>, "one name per message");
  return kNames[m.index()];
}

std::vector<std::string> ProtocolConfig::validate() const {
  std::vector<std::string> p;
  auto positive = [&](double v, const char* name) {
    if (!(std::isfinite(v) && v > 0)) p.push_back(std::string(name) + " must be a positive number of seconds");
  };
  positive(heartbeat_s, "heartbeat_s");
  positive(lease_s, "lease_s");
  positive(join_lease_s, "join_lease_s");
  positive(answer_s, "answer_s");
  positive(retry_s, "retry_s");
  positive(retry_max_s, "retry_max_s");
  positive(resend_s, "resend_s");
  positive(resend_max_s, "resend_max_s");
  positive(join_s, "join_s");
  positive(server_gone_s, "server_gone_s");
  positive(node_takeover_s, "node_takeover_s");
  positive(bye_s, "bye_s");
  if (!(std::isfinite(join_interval_s) && join_interval_s >= 0 && join_interval_s <= 600))
    p.push_back("join_interval_s must be in 0..600 s");
  if (p.empty() && lease_s <= 2 * heartbeat_s) p.push_back("lease_s must exceed two heartbeat periods");
  if (p.empty() && join_lease_s < lease_s) p.push_back("join_lease_s must be >= lease_s");
  if (p.empty() && retry_max_s < retry_s) p.push_back("retry_max_s must be >= retry_s");
  if (p.empty() && resend_max_s < resend_s) p.push_back("resend_max_s must be >= resend_s");
  return p;
}

}  // namespace aquafel
