#pragma once
/// Starting the roles as separate OS processes and waiting for them (bounded).
#include <string>
#include <sys/types.h>
#include <vector>

namespace aquafel::tools {

struct ProcessSpec {
  std::string role;   ///< server | node | vehicle
  int id = 0;
  std::vector<std::string> argv;  ///< argv[0] = executable path
  std::string log_path;           ///< stdout and stderr go here
  std::string netns;              ///< run inside this network namespace ("" = none)
};

struct ProcessResult {
  std::string role;
  int id = 0;
  pid_t pid = -1;
  int exit_code = -1;  ///< -1 = killed on timeout, 128 + n = killed by signal n
};

/// Starts every process; waits until all ended or `timeout_s` passed (then kills the rest).
/// Throws std::runtime_error if a process cannot be started.
std::vector<ProcessResult> run_processes(const std::vector<ProcessSpec>& specs, double timeout_s);

/// Starts one background process (a service such as the discovery server); stop_process() ends it.
pid_t start_process(const ProcessSpec& spec);
void stop_process(pid_t pid);

/// Folder of the role executables: $AQUAFEL_BIN_DIR, else next to this executable's build tree
/// (../server/aquafel-server) or the same folder (installed).
std::string role_executable(const std::string& name);

}  // namespace aquafel::tools
