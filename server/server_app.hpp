#pragma once
/// The server's DDS edge: runs aquafel::MissionServer in lock-step over the topics of the
/// registry. All decisions are the core's; this class moves messages and waits (bounded).
#include <memory>
#include <string>

#include "aquafel/app/role_options.hpp"
#include "aquafel/core/server.hpp"

namespace aquafel::server {

class ServerApp {
 public:
  ServerApp(const app::RoleOptions& options, const io::Scenario& scenario);
  ~ServerApp();
  /// Runs the mission to the end; returns the process exit code.
  int run();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aquafel::server
