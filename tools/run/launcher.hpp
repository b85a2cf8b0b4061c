#pragma once
/// Starting the roles as separate OS processes and waiting for them (bounded).
#include <functional>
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
  bool deferred = false;          ///< not started with the others: the supervisor may start() it
};

struct ProcessResult {
  std::string role;
  int id = 0;
  pid_t pid = -1;
  int exit_code = -1;  ///< -1 = killed on timeout, 128 + n = killed by signal n (last instance)
  int restarts = 0;    ///< times the supervisor started it again
  bool orphan = false; ///< still running at the timeout (killed then)
  bool started = true; ///< false: a deferred process the supervisor never started (exit_code 0)
};

/// What a supervisor may do to the running processes (scripted faults), by index in the specs.
class ProcessControl {
 public:
  virtual ~ProcessControl() = default;
  /// SIGKILL by PID (no-op when it is not running).
  virtual void kill(int index) = 0;
  /// Starts it again with the same command line; its log is appended to.
  virtual void restart(int index) = 0;
  virtual bool running(int index) const = 0;
  /// Starts a deferred process, its command line extended by `extra_args` (kept for restarts),
  /// in network namespace `netns` instead of its spec's when not empty (a role that shares
  /// another's host); no-op when it was started already.
  virtual void start(int index, const std::vector<std::string>& extra_args, const std::string& netns) = 0;
  virtual bool started(int index) const = 0;
};
/// Called every few milliseconds with the seconds since the start.
using Supervisor = std::function<void(ProcessControl&, double elapsed_s)>;

/// Starts every process; waits until all ended or `timeout_s` passed (then kills the rest and
/// marks them orphans). `supervise` (optional) may kill and restart processes meanwhile.
/// Throws std::runtime_error if a process cannot be started.
std::vector<ProcessResult> run_processes(const std::vector<ProcessSpec>& specs, double timeout_s,
                                         const Supervisor& supervise = {});

/// Starts one background process (a service such as the discovery server); stop_process() ends it.
pid_t start_process(const ProcessSpec& spec);
void stop_process(pid_t pid);

/// Folder of the role executables: $AQUAFEL_BIN_DIR, else next to this executable's build tree
/// (../server/aquafel-server) or the same folder (installed).
std::string role_executable(const std::string& name);

}  // namespace aquafel::tools
