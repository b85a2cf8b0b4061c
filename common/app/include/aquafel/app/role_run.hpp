#pragma once
/// What every role executable does around its loop: collect one state per vehicle for a tick
/// (lock-step), and run the loop with errors logged and traffic counters written.
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "aquafel/app/role_options.hpp"
#include "aquafel/core/messages.hpp"
#include "aquafel/dds/endpoint.hpp"
#include "aquafel/dds/idl.hpp"
#include "aquafel/dds/participant.hpp"

namespace aquafel::app {

/// One state per vehicle (ids 0..vehicles-1) with this tick; states of other ticks are dropped,
/// unknown vehicles logged. Throws std::runtime_error after `timeout` without all of them.
std::vector<VehicleState> collect_states(dds::Reader<aquafel_idl::VehicleState>& reader, int vehicles,
                                         std::int64_t tick, std::chrono::milliseconds timeout,
                                         spdlog::logger& log);

/// The zone plan published for this tick (lock-step switch); throws after `timeout`.
ZonePlan wait_zone_plan(dds::Reader<aquafel_idl::ZonePlan>& reader, std::int64_t tick,
                        std::chrono::milliseconds timeout);

/// Runs `body` (returns the exit code); an exception is logged and gives exit code 1. Then, with
/// --out, writes the participant's traffic counters to OUT/traffic.json.
int run_role(const RoleOptions& options, spdlog::logger& log, const std::string& role, int id,
             const dds::Participant& participant, const std::function<int()>& body);

}  // namespace aquafel::app
