/// aquafel-server: the central server of a monitoring mission (lock-step over Fast DDS).
#include <cstdio>

#include "aquafel/app/role_run.hpp"

#include "server_app.hpp"

static const char* kDescription = R"(aquafel-server - central server of an AquaFeL-PSO monitoring mission

Runs the mission of a scenario over DDS: announces it, ticks the fleet (lock-step), learns the
central GP from the vehicles' samples, splits the lake into action zones, assigns vehicles, and
merges the zone nodes' models into the final water-quality map (--out DIR/result.json).)";

int main(int argc, char** argv) {
  aquafel::app::RoleOptions opt;
  const auto parsed = aquafel::app::parse_role_options(argc, argv, aquafel::app::RoleProgram::kServer, kDescription, &opt);
  if (!parsed.proceed) return parsed.exit_code;
  try {
    const auto scenario = aquafel::io::load_scenario(opt.scenario);
    for (const auto& w : scenario.warnings) std::fprintf(stderr, "aquafel-server: warning: %s\n", w.c_str());
    aquafel::server::ServerApp app(opt, scenario);
    aquafel::app::exit_role(app.run());  // no DDS teardown (see exit_role)
  } catch (const std::exception& e) {
    std::fprintf(stderr, "aquafel-server: %s\n", e.what());
    return 1;
  }
}
