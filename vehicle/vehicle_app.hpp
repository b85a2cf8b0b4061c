#pragma once
/// The vehicle agent's DDS edge: runs aquafel::VehicleAgent on the server's lock-step commands,
/// with the guidance of its (sub)swarm, publishing its state and its samples.
#include <memory>

#include "aquafel/app/role_options.hpp"

namespace aquafel::vehicle {

class VehicleApp {
 public:
  VehicleApp(const app::RoleOptions& options, const io::Scenario& scenario);
  ~VehicleApp();
  int run();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aquafel::vehicle
