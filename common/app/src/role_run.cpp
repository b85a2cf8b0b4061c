#include "aquafel/app/role_run.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "aquafel/app/results.hpp"

namespace aquafel::app {
namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop = true; }
}  // namespace

ProtocolConfig protocol_config(const RoleOptions& o, const io::Scenario& s) {
  ProtocolConfig p = s.protocol;
  p.join_s = o.timeout_s;
  p.server_gone_s = o.timeout_s;
  return p;
}

// Four republications per guidance timeout, so a vehicle's watchdog never trips while its
// learner lives even when one or two are lost; changed guidance goes out at once. At real speed
// (120 s timeout) that is every 30 s; at time scale 400, every 75 ms.
// Re-announcing for the nodes that start with the plan helps only when announcements are rare
// (a radio link: 120 s); with the default 1 s a newcomer hears us within a second anyway. And a
// re-announcement (a user_data change) is not free: in the compose deployment, lock-step, the
// vehicles' answers to the switch did not reach the server for 15 s, through the 1-2-4-8 s
// re-announcements.
bool announce_on_plan(const io::Scenario& s) { return s.nodes_at_plan && s.dds.announcement_s > 5.0; }

dds::PortOptions port_options(const io::Scenario& s) {
  dds::PortOptions o;
  o.announce_on_plan = announce_on_plan(s);
  o.join_interval_s = s.protocol.join_interval_s;
  o.fleet = s.mission.vehicles;
  return o;
}

bool wait_turn_to_join(const io::Scenario& s, int k, const std::string& journal) {
  const double wait_s = s.protocol.due_s(k);
  std::error_code ec;
  if (wait_s <= 0 || (!journal.empty() && std::filesystem::file_size(journal, ec) > 0 && !ec)) return true;
  std::fprintf(stderr, "joining in turn: %.1f s from now (protocol.join_interval_s %.1f s, turn %d)\n", wait_s,
               s.protocol.join_interval_s, k);
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
  while (std::chrono::steady_clock::now() < until)
    if (stop_requested()) return false;
    else std::this_thread::sleep_for(std::chrono::milliseconds(50));
  return true;
}

double guidance_period_s(const io::Scenario& s) {
  return s.clock.guidance_timeout_s / s.clock.time_scale / 4.0;
}

bool stop_requested() {
  static std::once_flag once;
  std::call_once(once, [] {
    std::signal(SIGTERM, on_stop_signal);
    std::signal(SIGINT, on_stop_signal);
  });
  return g_stop;
}

std::uint32_t boot_id() {
  // Tenths of a second since 2026-01-01, so restarts a second apart differ and boots grow.
  const auto ds = std::chrono::duration_cast<std::chrono::milliseconds>(
                      std::chrono::system_clock::now().time_since_epoch()).count() / 100 - 17672832000LL;
  return static_cast<std::uint32_t>(std::max<long long>(1, ds));
}

void exit_role(int code) {
  spdlog::apply_all([](const std::shared_ptr<spdlog::logger>& l) { l->flush(); });
  std::fflush(nullptr);
  std::_Exit(code);
}

int run_role(const RoleOptions& o, spdlog::logger& log, const std::string& role, int id,
             const dds::Participant& participant, const std::function<int()>& body) {
  stop_requested();  // handlers in place before the role starts
  int code = 0;
  try {
    code = body();
  } catch (const std::exception& e) {
    log.error("{}", e.what());
    code = 1;
  }
  if (!o.out.empty()) {
    std::filesystem::create_directories(o.out);
    write_traffic(o.out + "/traffic.json", role, id, participant.traffic_report());
  }
  return code;
}

}  // namespace aquafel::app
