/// aquafel-vehicle: one vehicle agent of a monitoring mission (lock-step over Fast DDS).
#include <cstdio>

#include "aquafel/app/id_claim.hpp"

#include "vehicle_app.hpp"

static const char* kHelp = R"(aquafel-vehicle - vehicle agent of an AquaFeL-PSO monitoring mission

Moves with the swarm guidance of its (sub)swarm on every server tick, keeps itself in the water,
samples when told, and publishes its state and samples. The sensor is simulated from the
scenario's ground truth.

Usage:
  aquafel-vehicle --scenario PATH --id N [options]

  --id N               this vehicle's id, 0 .. vehicles-1, or "auto": claim the next free id
                       from the server (scaled containers)
)";

int main(int argc, char** argv) {
  auto opt = aquafel::app::parse_role_options(argc, argv, "aquafel-vehicle", kHelp, true);
  try {
    const auto scenario = aquafel::io::load_scenario(opt.scenario);
    if (opt.id == aquafel::app::RoleOptions::kAutoId) opt.id = aquafel::app::claim_id(opt, scenario, "vehicle");
    aquafel::vehicle::VehicleApp app(opt, scenario);
    return app.run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "aquafel-vehicle: %s\n", e.what());
    return 1;
  }
}
