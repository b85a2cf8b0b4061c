/// aquafel-node: the zone node of one action zone (federated learning, lock-step over Fast DDS).
#include <cstdio>

#include "aquafel/app/role_run.hpp"

#include "aquafel/app/id_claim.hpp"

#include "node_app.hpp"

static const char* kDescription = R"(aquafel-node - zone node of an AquaFeL-PSO monitoring mission (federated learning)

Collects the exploration samples, and from the phase switch on learns its action zone's GP from
them plus the samples of the vehicles assigned to its zone, guides that sub-swarm, and sends its
model grid (mean and std) to the server at the end. A node whose zone does not exist in the plan
stays idle until the mission ends.)";

int main(int argc, char** argv) {
  aquafel::app::RoleOptions opt;
  const auto parsed = aquafel::app::parse_role_options(argc, argv, aquafel::app::RoleProgram::kNode, kDescription, &opt);
  if (!parsed.proceed) return parsed.exit_code;
  try {
    const auto scenario = aquafel::io::load_scenario(opt.scenario);
    for (const auto& w : scenario.warnings) std::fprintf(stderr, "aquafel-node: warning: %s\n", w.c_str());
    if (opt.id == aquafel::app::RoleOptions::kAutoId) opt.id = aquafel::app::auto_id(opt, scenario, "node");
    aquafel::node::NodeApp app(opt, scenario);
    aquafel::app::exit_role(app.run());  // no DDS teardown (see exit_role)
  } catch (const std::exception& e) {
    std::fprintf(stderr, "aquafel-node: %s\n", e.what());
    return 1;
  }
}
