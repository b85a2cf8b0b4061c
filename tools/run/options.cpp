#include "run/options.hpp"

#include "aquafel/cli/cli.hpp"

namespace aquafel::tools {
namespace {
const char* kDescription = R"(aquafel-run - run one monitoring scenario and gather its results

Starts the central server, the zone nodes (federated; scenario topology.nodes: at-start = one per
possible action zone with the mission, the lock-step default; at-plan = with the plan, only for
the zones that exist, the real-time default) and one vehicle agent per vehicle as separate OS
processes talking over Fast DDS, waits for the mission to
end, and gathers into DIR: report.json (metrics, processes, traffic), figures/*.png, maps/ (GeoTIFF
and GeoJSON for a GIS), logs/*.log (one per process) and roles/*/ (each role's result and traffic
counters). Prints a summary table.)";
const char* kFooter = R"(Exit status: 0 when every process exited 0 and the mission finished; 1 otherwise (or on an
error, with the message on stderr); 2 on bad usage.)";

}  // namespace

cli::Outcome parse_run_options(int argc, const char* const* argv, RunOptions* out, std::ostream& out_stream,
                               std::ostream& err_stream) {
  RunOptions o;
  CLI::App app(kDescription, "aquafel-run");
  app.footer(kFooter);
  cli::setup(app, 20);
  app.add_option("scenario", o.scenario_path, "scenario file (see scenarios/README.md)")
      ->required()
      ->type_name("SCENARIO.yaml");
  app.add_option("--out", o.out, "results folder (created)")->required()->type_name("DIR");
  app.add_flag("--in-process", o.in_process, "run the same roles in this process (lock-step, no DDS)");
  app.add_flag("--isolate", o.isolate,
               "(root) every process in its own network namespace with its own address, veth to a bridge "
               "the runner creates and always removes; UDP only; discovery as a star (vehicles know only the "
               "server); adds each host's bytes on its interface, kbit/s (whole run and steady window) and "
               "bytes per mission hour to the report");
  app.add_option("--dds-profile", o.dds_profile,
                 "with --isolate: run the container topology with the containers' DDS profile file F "
                 "(docker/dds-containers.xml): the compose network's subnet 172.28.0.0/24, hosts from "
                 "172.28.0.2 on, as in docker/compose.yaml")
      ->type_name("F");
  app.add_flag("--collect", o.collect,
               "start nothing: DIR/roles/ already holds the role folders of a run started elsewhere "
               "(docker/compose.yaml writes them on its results volume: server, node-HOST, vehicle-HOST, "
               "each with traffic.json and wire.json, the container's eth0 counters); gather them into "
               "the report like a run of ours (its wall_s is then the gathering's, not the mission's)");
  app.add_option("--capture", o.capture,
                 "with --isolate: record every frame crossing the bridge into the pcap file F (tcpdump), "
                 "e.g. to check that nothing readable is on the wire")
      ->type_name("F");
  app.add_option("--domain", o.domain, "DDS domain id (default: the scenario's dds.domain)")
      ->check(CLI::Range(0, 232))
      ->type_name("N");
  app.add_option("--pki", o.pki,
                 "DDS Security: the fleet's PKI (aquafel-pki init DIR --vehicles N); default: a fresh one "
                 "for this run in DIR/pki (OUT/pki). Security is on unless the scenario says dds: "
                 "{security: off} (INSECURE)")
      ->type_name("DIR");
  app.add_option("--timeout", o.timeout_s, "stop every process after S seconds (default 120)")
      ->check(CLI::Range(1.0, 86400.0))
      ->type_name("S");
  app.add_flag("--ros2-names", o.ros2_names,
               "ROS 2 naming for every role (--ros2-names on each; as the scenario's dds: {ros2_names: "
               "true}): topics rt/aquafel/..., ROS 2 type names, so ROS 2 tools on the same domain read the "
               "fleet (README, \"From ROS 2\")");
  app.add_flag("--no-figures{false}", o.figures, "skip the PNG figures");
  app.add_flag("--no-faults", o.no_faults, "ignore the scenario's faults: list (its clean twin)");
  app.add_option("--fault", o.fault_texts,
                 "a scripted fault, repeatable, as in the scenario's faults: list (a YAML flow mapping): "
                 "'{at: 0.4, kill: vehicle/2}', '{at: 0.6, kill: server, restart_after_s: 3}', '{at_s: 5, "
                 "kill: node/1, restart_after_s: 2}', '{loss: 0.2}', '{at: 0.3, partition: vehicle/1, "
                 "for_s: 30}' and '{rate_kbps: 64}' (every vehicle's link shaped with tc tbf; these three need "
                 "--isolate). at = fraction of the mission (leading vehicle's "
                 "distance / budget), at_s = wall seconds after the start. Kills are SIGKILL by PID; "
                 "restarts use the same command line. The report lists each fault with when it was "
                 "detected and recovered, and the delivery counts.")
      ->type_name("SPEC")
      ->take_all()
      ->allow_extra_args(false);
  const cli::Outcome parsed = cli::parse(app, argc, argv, out_stream, err_stream);
  if (!parsed.proceed) return parsed;
  auto bad = [&err_stream](const std::string& m) { return cli::usage_error(err_stream, "aquafel-run", m); };
  if (!o.capture.empty() && !o.isolate) return bad("--capture needs --isolate");
  if (!o.dds_profile.empty() && !o.isolate) return bad("--dds-profile needs --isolate");
  if (o.collect && (o.in_process || o.isolate || !o.fault_texts.empty()))
    return bad("--collect gathers a finished run: no --in-process, --isolate or --fault");
  if (o.in_process && o.isolate) return bad("--isolate needs separate processes, not --in-process");
  *out = std::move(o);
  return parsed;
}

}  // namespace aquafel::tools
