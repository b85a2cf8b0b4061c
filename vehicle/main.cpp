/// aquafel-vehicle: one vehicle agent of a monitoring mission (lock-step over Fast DDS).
#include <cstdio>

#include "aquafel/app/role_run.hpp"

#include "aquafel/app/id_claim.hpp"

#include "vehicle_app.hpp"

static const char* kDescription = R"(aquafel-vehicle - vehicle agent of an AquaFeL-PSO monitoring mission

Moves with the swarm guidance of its (sub)swarm on every server tick, keeps itself in the water,
samples when told, and publishes its state and samples. The sensor is simulated from the
scenario's ground truth.)";

int main(int argc, char** argv) {
  aquafel::app::RoleOptions opt;
  const auto parsed = aquafel::app::parse_role_options(argc, argv, aquafel::app::RoleProgram::kVehicle, kDescription, &opt);
  if (!parsed.proceed) return parsed.exit_code;
  try {
    const auto scenario = aquafel::io::load_scenario(opt.scenario);
    for (const auto& w : scenario.warnings) std::fprintf(stderr, "aquafel-vehicle: warning: %s\n", w.c_str());
    if (opt.id == aquafel::app::RoleOptions::kAutoId) opt.id = aquafel::app::auto_id(opt, scenario, "vehicle");
    if (!aquafel::app::wait_turn_to_join(scenario, opt.id, opt.out.empty() ? "" : opt.out + "/vehicle.journal"))
      return 0;  // stopped before its turn
    aquafel::vehicle::VehicleApp app(opt, scenario);
    aquafel::app::exit_role(app.run());  // no DDS teardown (see exit_role)
  } catch (const std::exception& e) {
    std::fprintf(stderr, "aquafel-vehicle: %s\n", e.what());
    return 1;
  }
}
