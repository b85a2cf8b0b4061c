#pragma once
/// The command line of aquafel-run (CLI11), parsed into a plain struct.
#include <ostream>
#include <string>
#include <vector>

#include "aquafel/cli/outcome.hpp"

namespace aquafel::tools {

/// The command line of aquafel-run.
struct RunOptions {
  std::string scenario_path, out;
  bool figures = true, in_process = false, isolate = false, collect = false;
  int domain = -1;
  std::string dds_profile, pki, capture;
  std::vector<std::string> fault_texts;
  bool no_faults = false;
  bool ros2_names = false;  ///< --ros2-names: every role with ROS 2 naming (or the scenario's dds.ros2_names)
  double timeout_s = 120.0;
};

/// Parses argv; --help prints to `out_stream` (exit 0), bad usage to `err_stream` (exit 2, naming
/// the option). Never exits the process.
cli::Outcome parse_run_options(int argc, const char* const* argv, RunOptions* out, std::ostream& out_stream,
                               std::ostream& err_stream);

}  // namespace aquafel::tools
