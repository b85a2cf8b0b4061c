#pragma once
/// Scripted faults for aquafel-run: kills by PID (and restarts with the same command line) at a
/// fraction of the mission or at a wall time, loss on every link and partitions of one host
/// (nftables in the runner's namespaces). Also what the report says about them.
#include <functional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "aquafel/core/run_result.hpp"
#include "aquafel/io/scenario.hpp"
#include "run/launcher.hpp"
#include "run/netns.hpp"

namespace aquafel::tools {

class FaultScript {
 public:
  /// `index_of` maps a role address to its process index; `net` is null without --isolate
  /// (then only kills are allowed: the constructor throws naming a fault that needs it).
  FaultScript(std::vector<io::FaultSpec> faults, std::function<int(const Address&)> index_of,
              IsolatedNetwork* net, std::string progress_path);
  /// Called by the process supervisor.
  void tick(ProcessControl& control, double elapsed_s);
  /// One vehicle's failsafe record (its failsafe.csv): Unix time, true = started holding,
  /// false = guidance came back.
  using FailsafeLog = std::vector<std::pair<double, bool>>;
  /// The report's "faults" list, from the server's recorded events (Unix times) and the
  /// vehicles' failsafe records (one per vehicle folder).
  nlohmann::json report(const RunResult& result, const std::vector<FailsafeLog>& failsafe = {}) const;
  bool empty() const { return faults_.empty(); }
  /// The process's last instance was killed by a fault (its non-zero exit is expected).
  bool killed(int index) const { return killed_.count(index) > 0; }

 private:
  struct Applied {
    io::FaultSpec spec;
    double at_s = -1.0;       ///< runner seconds when applied (-1: not yet)
    double at_unix = 0.0;
    double restart_s = -1.0;  ///< when it was restarted (kill)
    double heal_s = -1.0;     ///< when the partition ended
    bool finished = false;
  };
  double progress();
  std::vector<Applied> faults_;
  std::function<int(const Address&)> index_of_;
  IsolatedNetwork* net_;
  std::string progress_path_;
  double progress_ = 0.0, progress_read_ = -1.0;
  double unix0_;  ///< Unix time of elapsed 0
  std::set<int> killed_;
};

}  // namespace aquafel::tools
