#pragma once
/// `aquafel-run --collect`: the report of a run started elsewhere, one role per container
/// (docker/compose.yaml and docker/entry.sh), from the role folders its results volume holds.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "aquafel/core/messages.hpp"

namespace aquafel::tools {

/// The role folders under DIR/roles/ ("server", "node-HOST", "vehicle-HOST"), sorted; throws
/// when there are none.
std::vector<std::string> role_folders(const std::string& dir);

/// Adds a `processes` entry per folder and, from each folder's wire.json (the container's eth0
/// counters when its role exited), `traffic.interfaces`. A folder without wire.json is a
/// container that was killed (listed with `killed: true`, not counted as a failure: the one who
/// killed it knows). Returns false when a role exited non-zero.
/// The samples in a vehicle's store (OUT/samples.csv: mission_s, vehicle, boot, seq, x_cells,
/// y_cells, lat, lon, value, status); `*lines` = its sample lines (unreadable ones included).
std::vector<Sample> read_sample_store(const std::string& path, long* lines);

bool collect_containers(const std::string& dir, const std::vector<std::string>& tags, nlohmann::json& report);

}  // namespace aquafel::tools
