#pragma once
/// What every role executable does around its role: the protocol's timers from the options, a
/// stop flag set by SIGTERM / SIGINT, and the run with errors logged and traffic written.
#include <functional>
#include <string>

#include <spdlog/spdlog.h>

#include "aquafel/app/role_options.hpp"
#include "aquafel/core/protocol.hpp"
#include "aquafel/dds/bus.hpp"
#include "aquafel/dds/participant.hpp"

namespace aquafel::app {

/// Protocol timers: joining and the server's silence are bounded by --timeout.
ProtocolConfig protocol_config(const RoleOptions& options, const io::Scenario& scenario);

/// Secured server and vehicles re-announce themselves while the zone nodes start with the plan,
/// when the scenario announces rarely (dds.announcement_s > 5 s).
bool announce_on_plan(const io::Scenario& scenario);
/// The DDS port options the server and the vehicles share: re-announcements for the zone nodes
/// that start with the plan (announce_on_plan), at the scenario's join pace.
dds::PortOptions port_options(const io::Scenario& scenario);
/// A fleet that joins one at a time (protocol.join_interval_s > 0): vehicle `k` waits k
/// intervals before it makes its participant, so its secured start-up has the radio to itself.
/// Not when it restarts into a mission it was in (`journal` exists and is not empty). Prints
/// what it waits for; false when a stop was requested meanwhile (SIGTERM, SIGINT).
bool wait_turn_to_join(const io::Scenario& scenario, int k, const std::string& journal);
/// Real time: how often a learner republishes guidance, well inside the vehicles' failsafe
/// timeout at the scenario's time scale (and at most every 0.25 s).
double guidance_period_s(const io::Scenario& scenario);

/// Installs the SIGTERM / SIGINT handlers (systemctl stop, Ctrl-C) once; true once one arrived.
bool stop_requested();

/// A boot id for (vehicle, boot, seq): the wall clock in seconds at start, distinct per restart.
std::uint32_t boot_id();

/// Ends the process with `code` once the role's files are written, without tearing Fast DDS
/// down: Fast DDS 2.9.1 can abort (PDP::check_remote_participant_liveliness assertion) when a
/// participant is destroyed while a SIGKILLed peer's lease expires (seen in CI). The roles'
/// endpoints (port, writers, readers) end here too, not with their scope: deleting a role's
/// readers and writers while the whole fleet leaves at the mission's end corrupted Fast DDS's
/// heap in 3 of about 8 CI runs ("double free or corruption", "malloc(): mismatching
/// next->prev_size" in a vehicle after its last log line). Logs and streams are flushed first.
[[noreturn]] void exit_role(int code);

/// Runs `body` (returns the exit code); an exception is logged and gives exit code 1. Then, with
/// --out, writes the participant's traffic counters to OUT/traffic.json.
int run_role(const RoleOptions& options, spdlog::logger& log, const std::string& role, int id,
             const dds::Participant& participant, const std::function<int()>& body);

}  // namespace aquafel::app
