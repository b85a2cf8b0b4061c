/// aquafel-vehicle: one vehicle agent of a monitoring mission (lock-step over Fast DDS).
#include <cstdio>

#include "aquafel/app/role_run.hpp"

#include "aquafel/app/id_claim.hpp"

#include "vehicle_app.hpp"

static const char* kHelp = R"(aquafel-vehicle - vehicle agent of an AquaFeL-PSO monitoring mission

Moves with the swarm guidance of its (sub)swarm on every server tick, keeps itself in the water,
samples when told, and publishes its state and samples. The sensor is simulated from the
scenario's ground truth.

Usage:
  aquafel-vehicle --scenario PATH --id N [options]

  --position SPEC      simulated (default: the agent's kinematics) or gpsd[:HOST[:PORT]]
                       (libgps; the map must come from a lon/lat outline)
  --sensor SPEC        simulated (default: the scenario's ground truth), replay:FILE.csv
                       (a recorded log "time_s,value", read by mission time), udp:[ADDR:]PORT or
                       serial:DEVICE (an instrument writing one "value" or "...,value" line per
                       reading; the latest is used)
  --waypoints SPEC     none (default), dds (topic "aquafel/waypoint": vehicle, seq, x, y, lat,
                       lon, hold), udp:HOST:PORT or serial:DEVICE: the next waypoint for an
                       autopilot bridge, one line per decision:
                       $AQWPT,<seq>,<lat>,<lon>,<x_cells>,<y_cells>  ($AQHLD,... while holding)
  --hold-sample S      failsafe (real time): when the latest guidance is older than the
                       scenario's clock.guidance_timeout_s the vehicle holds position and
                       samples every S mission seconds (default 10) into its local store
                       (--out DIR/samples.csv, status "held"); they are sent when guidance
                       returns
  --id N               this vehicle's id, 0 .. vehicles-1, or "auto": claim the next free id
                       from the server (scaled containers)
)";

int main(int argc, char** argv) {
  auto opt = aquafel::app::parse_role_options(argc, argv, "aquafel-vehicle", kHelp, true);
  try {
    const auto scenario = aquafel::io::load_scenario(opt.scenario);
    if (opt.id == aquafel::app::RoleOptions::kAutoId) opt.id = aquafel::app::auto_id(opt, scenario, "vehicle");
    aquafel::vehicle::VehicleApp app(opt, scenario);
    aquafel::app::exit_role(app.run());  // no DDS teardown (see exit_role)
  } catch (const std::exception& e) {
    std::fprintf(stderr, "aquafel-vehicle: %s\n", e.what());
    return 1;
  }
}
