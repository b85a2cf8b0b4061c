#pragma once
/// report.json's `model` entry and the run's peak memory (issue 11).
#include <nlohmann/json.hpp>

#include "aquafel/core/run_result.hpp"

namespace aquafel::tools {

/// {"backend", "cells", "nodes", "samples", "refreshes", "refresh_s_median", "refresh_s_max"}
/// of the central learner (refreshes of the learners the server process ran).
nlohmann::json model_report(const ModelStats& m);

/// Peak resident set size in MB of this process and of the largest of its waited-for children
/// (getrusage: the roles when aquafel-run started them, itself with --in-process).
nlohmann::json peak_rss_report();

}  // namespace aquafel::tools
