#pragma once
/// Wire rates of an isolated run (--isolate): every host's interface counters sampled once a
/// second, so the report can give average rates over the whole run and over its steady part
/// (from the mission's start, when the server first reports progress, to the first exit).
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "run/netns.hpp"

namespace aquafel::tools {

class WireRates {
 public:
  /// `progress_path`: the server's progress.json (its first fraction > 0 starts the steady window).
  WireRates(const IsolatedNetwork& net, std::string progress_path, double period_s = 1.0);
  /// Called by the run loop with the run's elapsed seconds; samples when a period has passed.
  void tick(double elapsed_s);
  /// Marks the first exit of a role (ends the steady window).
  void mark_first_exit(double elapsed_s);
  /// "hosts": per host name, kbit/s sent and received over the sampled run and over the steady
  /// window; "steady_window_s": [from, to]; "sampled_s": [first, last].
  nlohmann::json report() const;

 private:
  struct Snapshot {
    double t;
    std::vector<std::pair<unsigned long long, unsigned long long>> hosts;  ///< (tx, rx)
  };
  const IsolatedNetwork& net_;
  std::string progress_path_;
  double period_s_;
  double steady_from_ = -1.0, first_exit_ = -1.0;
  std::vector<Snapshot> samples_;
};

}  // namespace aquafel::tools
