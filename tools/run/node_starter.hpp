#pragma once
/// Zone nodes started with the plan (scenario `topology: {nodes: at-plan}`): the runner waits
/// for the server's progress.json to name the zones that exist and their vehicles, then starts
/// node K for each zone K, in an isolated network with the server and the zone's own vehicles
/// as its only initial peers. Nodes of zones that do not exist never start. With
/// `topology: {placement: node-on-vehicle}` node K starts on the host of its zone's first vehicle
/// (its network namespace), as it would run on one of its zone's boats. Nodes start kStaggerS
/// apart: sixteen secured participants starting at once starved two cores for over the 4 s
/// lease (every vehicle was declared lost); or the scenario's join interval apart
/// (protocol.join_interval_s: node k is due k intervals after the plan) when that is longer.
#include <functional>
#include <string>
#include <vector>

#include "run/launcher.hpp"

namespace aquafel::tools {

class NodeStarter {
 public:
  /// How node k starts: extra arguments (interfaces, initial peers) and the namespace of the
  /// host it shares ("" = its own).
  struct Start {
    std::vector<std::string> args;
    std::string netns;
  };
  /// `node_index(k)`: the spec index of node k; `start_of(k, assignment)`: how it starts.
  NodeStarter(std::string progress_path, int nodes, std::function<int(int)> node_index,
              std::function<Start(int, const std::vector<int>&)> start_of, double join_interval_s = 0.0);
  void tick(ProcessControl& control, double elapsed_s);
  bool done() const { return done_; }
  int zones() const { return zones_; }
  double started_at_s() const { return started_at_; }

 private:
  std::string progress_path_;
  int nodes_;
  std::function<int(int)> node_index_;
  std::function<Start(int, const std::vector<int>&)> start_of_;
  static constexpr double kStaggerS = 0.25;
  double stagger_s_ = kStaggerS;
  double last_read_ = -1.0, started_at_ = -1.0, last_start_ = -1e9;
  bool done_ = false;
  int zones_ = -1, next_ = 0;
  std::vector<int> assignment_;
};

}  // namespace aquafel::tools
