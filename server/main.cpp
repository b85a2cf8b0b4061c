/// aquafel-server: the central server of a monitoring mission (lock-step over Fast DDS).
#include <cstdio>

#include "aquafel/app/role_run.hpp"

#include "server_app.hpp"

static const char* kHelp = R"(aquafel-server - central server of an AquaFeL-PSO monitoring mission

Runs the mission of a scenario over DDS: announces it, ticks the fleet (lock-step), learns the
central GP from the vehicles' samples, splits the lake into action zones, assigns vehicles, and
merges the zone nodes' models into the final water-quality map (--out DIR/result.json).

Usage:
  aquafel-server --scenario PATH [options]

  --pause-guidance A:D  fault injection (real time, tests): publish no guidance from A to A+D
                        wall seconds after the start

)";

int main(int argc, char** argv) {
  const auto opt = aquafel::app::parse_role_options(argc, argv, "aquafel-server", kHelp, false);
  try {
    const auto scenario = aquafel::io::load_scenario(opt.scenario);
    aquafel::server::ServerApp app(opt, scenario);
    aquafel::app::exit_role(app.run());  // no DDS teardown (see exit_role)
  } catch (const std::exception& e) {
    std::fprintf(stderr, "aquafel-server: %s\n", e.what());
    return 1;
  }
}
