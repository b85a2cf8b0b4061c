#pragma once
/// Result files the roles write and the runner reads: the server's mission result and every
/// role's traffic counters.
#include <string>
#include <vector>

#include "aquafel/core/simulator.hpp"
#include "aquafel/dds/traffic.hpp"

namespace aquafel::app {

/// Writes `run` (final map on the water cells, tracks, distances, plan, counters) as JSON.
void write_run_result(const std::string& path, const RunResult& run);
/// Reads what write_run_result wrote (throws std::runtime_error naming the file on a problem).
RunResult read_run_result(const std::string& path);

/// {"fraction": leading vehicle's distance / budget, "tick"}, replaced atomically (a
/// supervisor reads it to apply faults at a fraction of the mission).
/// The role's refusals by reason key, {"rejections": {REASON: count}} (aquafel-run sums them).
void write_rejections(const std::string& path, const Rejections& r);
Rejections read_rejections(const std::string& path);
void write_progress(const std::string& path, double fraction, std::int64_t tick,
                    const std::vector<int>* assignment = nullptr, int zones = 0);

/// {"role", "id", "topics": {name: {sent_messages, sent_bytes, received_messages, received_bytes}}}
void write_traffic(const std::string& path, const std::string& role, int id,
                   const dds::TrafficReport& report);

}  // namespace aquafel::app
