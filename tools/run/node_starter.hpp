#pragma once
/// Zone nodes started with the plan (scenario `topology: {nodes: at-plan}`): the runner waits
/// for the server's progress.json to name the zones that exist and their vehicles, then starts
/// node K for each zone K, in an isolated network with the server and the zone's own vehicles
/// as its only initial peers. Nodes of zones that do not exist never start.
#include <functional>
#include <string>
#include <vector>

#include "run/launcher.hpp"

namespace aquafel::tools {

class NodeStarter {
 public:
  /// `node_index(k)`: the spec index of node k; `peers_of(k, assignment)`: the extra arguments
  /// for node k (initial peers), "" = none.
  NodeStarter(std::string progress_path, int nodes, std::function<int(int)> node_index,
              std::function<std::vector<std::string>(int, const std::vector<int>&)> extra_args);
  void tick(ProcessControl& control, double elapsed_s);
  bool done() const { return done_; }
  int zones() const { return zones_; }
  double started_at_s() const { return started_at_; }

 private:
  std::string progress_path_;
  int nodes_;
  std::function<int(int)> node_index_;
  std::function<std::vector<std::string>(int, const std::vector<int>&)> extra_args_;
  double last_read_ = -1.0, started_at_ = -1.0;
  bool done_ = false;
  int zones_ = -1;
};

}  // namespace aquafel::tools
