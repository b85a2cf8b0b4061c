#include "aquafel/app/role_run.hpp"

#include <filesystem>
#include <stdexcept>

#include "aquafel/app/results.hpp"
#include "aquafel/dds/convert.hpp"

namespace aquafel::app {

std::vector<VehicleState> collect_states(dds::Reader<aquafel_idl::VehicleState>& reader, int v,
                                         std::int64_t tick, std::chrono::milliseconds timeout,
                                         spdlog::logger& log) {
  std::vector<VehicleState> states(v);
  std::vector<bool> have(v, false);
  int got = 0;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::vector<aquafel_idl::VehicleState> in;
  while (got < v) {
    if (!reader.wait(std::chrono::milliseconds(200)) && std::chrono::steady_clock::now() > deadline)
      throw std::runtime_error("timed out waiting for vehicle states of tick " + std::to_string(tick) + " (" +
                               std::to_string(got) + "/" + std::to_string(v) + ")");
    in.clear();
    reader.take(in);
    for (const auto& m : in) {
      if (m.tick() != tick) continue;
      if (m.vehicle() < 0 || m.vehicle() >= v) {
        log.warn("state from unknown vehicle {} ignored", m.vehicle());
        continue;
      }
      if (have[m.vehicle()]) continue;
      try {
        states[m.vehicle()] = dds::from_idl(m);
      } catch (const std::exception& e) {
        log.warn("malformed state dropped: {}", e.what());
        continue;
      }
      have[m.vehicle()] = true;
      ++got;
    }
  }
  return states;
}

ZonePlan wait_zone_plan(dds::Reader<aquafel_idl::ZonePlan>& reader, std::int64_t tick,
                        std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::vector<aquafel_idl::ZonePlan> in;
  for (;;) {
    in.clear();
    reader.take_n(in, 1, std::chrono::milliseconds(200));
    for (const auto& p : in)
      if (p.tick() == tick) return dds::from_idl(p);
    if (std::chrono::steady_clock::now() > deadline)
      throw std::runtime_error("no zone plan for the switch at tick " + std::to_string(tick));
  }
}

int run_role(const RoleOptions& o, spdlog::logger& log, const std::string& role, int id,
             const dds::Participant& participant, const std::function<int()>& body) {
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
