#pragma once
/// Scenario files (YAML): the map, the ground truth, the fleet, the planner and profile, the
/// distances, the clock and the DDS settings. See scenarios/README.md for the format.
#include <optional>
#include <string>
#include <vector>

#include "aquafel/core/mission.hpp"
#include "aquafel/core/protocol.hpp"
#include "aquafel/core/truth.hpp"

namespace aquafel::io {

/// Longest distance a vehicle may be given (distances_km.total): a sanity bound against absurd
/// or overflowing values. The dense GP's capacity (aquafel/core/capacity.hpp) is usually tighter.
constexpr double kMaxDistanceKm = 1000.0;

enum class ClockMode { kLockStep, kRealTime };

struct ClockConfig {
  ClockMode mode = ClockMode::kLockStep;
  double time_scale = 1.0;      ///< real time: simulated seconds per wall second
  double speed_mps = 2.0;       ///< real time: vehicle speed (paper: 2 m/s)
  double guidance_timeout_s = 30.0;  ///< real time: hold position when guidance is older (simulated s)
};

struct DdsConfig {
  int domain = 0;
  std::string transport = "localhost";  ///< transport profile name (localhost, shm, udp, ...)
  std::string profiles_file;            ///< optional Fast DDS XML profiles file
  /// DDS Security (authentication, access control, encryption). `dds: {security: off}` is the
  /// explicit, INSECURE opt-out: then any participant on the domain is trusted.
  bool security = true;
  /// Participant announcements every this many seconds after the start-up burst
  /// (dds::TransportOptions::announcement_s): the idle cost of discovery on a radio link.
  double announcement_s = 1.0;
  /// Reliable writers' heartbeat period in ms (dds::TransportOptions::heartbeat_ms): about the
  /// link's round trip on a lossy link.
  int heartbeat_ms = 20;
  /// A narrow radio link (dds::TransportOptions::pace_kbps): each participant paces what it
  /// sends to this many kbit/s, handshakes only to their hosts; 0 = off.
  double pace_kbps = 0.0;
  /// ROS 2 naming (dds::TransportOptions::ros2_names): topics "rt/aquafel/...", ROS 2 type
  /// names, so `ros2 topic echo /aquafel/sample` reads a running fleet (README, "From ROS 2").
  bool ros2_names = false;
  /// Vehicles publish sensor_msgs/NavSatFix on "aquafel/vehicle_N/fix"; unset = as ros2_names.
  std::optional<bool> navsatfix;
};

/// A scripted fault (scenario `faults:` list, or aquafel-run --fault with the same YAML flow
/// mapping), e.g. {at: 0.4, kill: vehicle/2}, {at: 0.6, kill: server, restart_after_s: 3},
/// {loss: 0.2}, {at: 0.3, partition: vehicle/1, for_s: 30}, {rate_kbps: 64}.
struct FaultSpec {
  enum class Kind { kKill, kLoss, kPartition, kRate };
  Kind kind = Kind::kKill;
  std::string text;              ///< the spec as written (for the report)
  double at = -1.0;              ///< fraction of the mission: leading vehicle's distance / budget
  double at_s = -1.0;            ///< or wall seconds after the start
  Address target;                ///< kill / partition
  double restart_after_s = -1.0; ///< kill: restart with the same command line (< 0: never)
  double for_s = 0.0;            ///< partition: how long
  double loss = 0.0;             ///< loss: drop probability on every link, whole run
  /// rate: every vehicle's link shaped to this many kbit/s each way (tc tbf), whole run; e.g.
  /// {rate_kbps: 64}, a SiK-class telemetry radio.
  double rate_kbps = 0.0;
  /// Loss and partitions are made with nftables in the runner's namespaces.
  bool needs_isolation() const { return kind != Kind::kKill; }
};

/// One ground truth as a scenario gives it (`truth:` or a parameter's `truth:`).
struct TruthSpec {
  std::vector<ShekelPeak> peaks;
  std::optional<std::uint64_t> seed;  ///< generate.seed: the truth is generated from it
  std::optional<std::uint64_t> file_seed;  ///< a JSONL file's line: its seed (names the truth only)
  double scale = 1.0;
  std::string grid_path;
  struct Drift {
    double speed_mps = 0.0;
    double heading_deg = 0.0;
  } drift;
};

struct Scenario {
  std::string name;
  std::string path;      ///< the file it was read from
  std::string map_path;  ///< resolved
  double cell_size_m = 100.0;
  MissionConfig mission;
  /// Ground truth: explicit peaks, generated (seed), a JSONL file line, or a grid CSV.
  std::vector<ShekelPeak> peaks;
  std::optional<std::uint64_t> truth_seed;
  std::optional<std::uint64_t> truth_file_seed;  ///< TruthSpec::file_seed of the first truth
  /// truth.generate.scale: peaks sized for a grid `scale` times coarser (c x scale^2, inlet
  /// radius x scale), e.g. 10 on 10 m cells for the paper's 100 m peaks.
  double truth_scale = 1.0;
  std::string truth_grid_path;
  /// Moving pollution (`truth.drift` or `truth.generate.drift`): the peaks drift at speed_mps
  /// towards compass heading heading_deg (0 north, 90 east). Zero: a static truth.
  TruthSpec::Drift truth_drift;
  /// Several water parameters (`parameters: [{name, truth, range, weight, worse}]`, listed in
  /// mission.gp.parameters): the truth fields above are the first one's, these the others'.
  std::vector<TruthSpec> more_truths;
  /// Each parameter's field in a multi-value sensor line (`field:`, default its name).
  std::vector<std::string> sensor_fields;
  ClockConfig clock;
  DdsConfig dds;
  /// The protocol's liveliness timers and join pacing (`protocol: {heartbeat_s, lease_s,
  /// join_interval_s}`); the rest stays at its defaults. Wall seconds.
  ProtocolConfig protocol;
  /// Deployment (`topology: {nodes: at-plan | at-start}`, node-per-zone): aquafel-run starts the
  /// zone nodes with the plan, only for the zones that exist (at-plan, the default in real time),
  /// or with the mission, one per possible zone (at-start, the default in lock-step: idle ones
  /// stay idle and each node meets every vehicle, 2.6x the wire at 4 ASVs and 6.5x at 8 secured,
  /// but the nodes' joins stay off the switch, which at 20 % loss took over the join lease).
  bool nodes_at_plan = false;
  /// `topology: {placement: node-per-zone | node-on-vehicle}`: with node-on-vehicle, the zone
  /// node runs on one of its zone's boats (with --isolate: in the first assigned vehicle's
  /// network namespace, so the node and that vehicle talk off the radio). The boat is known
  /// from the plan, so it implies nodes at-plan. The role stays its own process and code.
  bool node_on_vehicle = false;
  /// `sensor: {payload_bytes: N}`: each sample carries N bytes of further (synthetic) sensor
  /// data on the wire, 0..4096 (a spectrum is about 1 KB); the learners ignore it. For measuring
  /// what richer samples cost each mode (tools/tradeoff_study.py).
  int sample_payload_bytes = 0;
  bool zone_length_given = false;  ///< mission.zone_length_km was set explicitly
  std::vector<FaultSpec> faults;
  /// Notices for the reader ("FILE:LINE: mission.safe_targets is deprecated: use ..."); the
  /// executables print them.
  std::vector<std::string> warnings;
};

/// One fault from its YAML flow mapping (aquafel-run --fault); throws std::runtime_error naming
/// the problem. `vehicles` / `federated` check the target exists.
FaultSpec parse_fault(const std::string& yaml_flow, int vehicles, bool federated);

/// Parses and validates; throws std::runtime_error naming the file, the line and the key for
/// every problem (unknown and duplicate keys are errors, so typos do not pass silently; so are
/// keys without a value, integers out of range, non-finite numbers and distances outside
/// (0, kMaxDistanceKm]).
Scenario parse_scenario(const std::string& yaml_text, const std::string& source);
Scenario load_scenario(const std::string& path);

/// Loads the scenario's map and builds its ground truth.
LakeMap scenario_map(const Scenario& s);
/// The mission for this map: the zone radius's lake length defaults to the map's shorter side.
/// Throws std::runtime_error naming the scenario and the map when the mission is beyond the
/// dense GP's capacity (dense_gp_capacity_problem).
MissionConfig scenario_mission(const Scenario& s, const LakeMap& map);
GroundTruth scenario_truth(const Scenario& s, const LakeMap& map);
/// Every water parameter's truth (one unless the scenario lists `parameters`).
std::vector<GroundTruth> scenario_truths(const Scenario& s, const LakeMap& map);
/// The scenario truth's drift in cells per unit of mission clock (zero: static).
Vec2 truth_drift(const Scenario& s);

}  // namespace aquafel::io
