#pragma once
/// The zone node's DDS edge: runs aquafel::ZoneNode for zone --id on the server's lock-step
/// commands: collects the exploration samples, learns its zone's GP from its vehicles' samples
/// (content-filtered, so other zones' samples never reach it), guides its sub-swarm and sends
/// its model grid to the server at the end.
#include <memory>

#include "aquafel/app/role_options.hpp"

namespace aquafel::node {

class NodeApp {
 public:
  NodeApp(const app::RoleOptions& options, const io::Scenario& scenario);
  ~NodeApp();
  int run();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aquafel::node
