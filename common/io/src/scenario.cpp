#include "aquafel/io/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include "aquafel/core/learner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "aquafel/core/capacity.hpp"
#include "aquafel/io/formats.hpp"
#include "aquafel/io/mission_params.hpp"

namespace {
// Every tool that reads a scenario times its learners' refreshes (report.json "model") with the
// steady clock: the core has none of its own.
double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
const bool kLearnerClockSet = (aquafel::set_learner_clock(&steady_seconds), true);
}  // namespace

namespace aquafel::io {
namespace {
struct Ctx {
  std::string source;
  std::vector<std::string> problems;
  void add(const YAML::Node& n, const std::string& what) {
    std::ostringstream o;
    o << source;
    if (n.IsDefined() && n.Mark().line >= 0) o << ":" << n.Mark().line + 1;
    o << ": " << what;
    problems.push_back(o.str());
  }
};

std::string join_lines(const std::vector<std::string>& lines) {
  std::string all;
  for (const auto& l : lines) all += (all.empty() ? "" : "\n") + l;
  return all;
}

/// Reports every key that appears twice in a mapping, at any depth (yaml-cpp 0.7 keeps both and
/// `node[key]` silently takes the first), and keys that are not plain scalars.
void check_duplicates(Ctx& c, const YAML::Node& n, const std::string& where) {
  if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i)
      check_duplicates(c, n[i], where + "[" + std::to_string(i) + "]");
    return;
  }
  if (!n.IsMap()) return;
  std::map<std::string, int> first_line;
  for (const auto& kv : n) {
    if (!kv.first.IsScalar()) {
      c.add(kv.first, "a key in " + (where.empty() ? std::string("the scenario") : where) +
                          " is not a plain name");
      continue;
    }
    const std::string k = kv.first.Scalar();
    const std::string path = where.empty() ? k : where + "." + k;
    const auto [it, fresh] = first_line.emplace(k, kv.first.Mark().line + 1);
    if (!fresh)
      c.add(kv.first,
            "duplicate key '" + path + "' (first at line " + std::to_string(it->second) + ")");
    check_duplicates(c, kv.second, path);
  }
}

/// Reports unknown keys; false (and a problem) when `map` is not a mapping.
bool check_keys(Ctx& c, const YAML::Node& map, const std::string& where,
                const std::set<std::string>& allowed) {
  if (!map.IsMap()) {
    c.add(map, where + " must be a mapping");
    return false;
  }
  for (const auto& kv : map) {
    const std::string k = kv.first.as<std::string>();
    if (!allowed.count(k)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      c.add(kv.first, "unknown key '" + k + "' in " + where + " (allowed: " + list + ")");
    }
  }
  return true;
}

bool finite_value(double v) { return std::isfinite(v); }
bool finite_value(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}
template <typename T>
bool finite_value(const T&) {
  return true;
}

/// Reads `section.key` (or `key` at the top level) when present. A key given without a value
/// (null or empty), an integer out of the type's range and a non-finite number are problems.
template <typename T>
bool get(Ctx& c, const YAML::Node& parent, const std::string& key, T* out,
         const std::string& section = "") {
  if (!parent.IsMap()) return false;  // reported by check_keys
  const YAML::Node n = parent[key];
  const std::string name = "'" + (section.empty() ? key : section + "." + key) + "'";
  if (!n.IsDefined()) return false;
  if (n.IsNull()) {  // an empty value's mark is the next token's: report at the key
    for (const auto& kv : parent)
      if (kv.first.IsScalar() && kv.first.Scalar() == key)
        c.add(kv.first, name + " has no value (give one or leave the key out)");
    return false;
  }
  const std::string text = n.IsScalar() ? n.Scalar() : "...";
  try {
    const T v = n.as<T>();
    if (!finite_value(v)) {
      c.add(n, name + " must be a finite number, not '" + text + "'");
      return false;
    }
    *out = v;
    return true;
  } catch (const YAML::Exception&) {
    if constexpr (std::is_integral_v<T>) {
      static const std::regex kInteger("[-+]?[0-9]+");
      if (std::regex_match(text, kInteger)) {
        c.add(n, name + " = " + text + " is out of range (" +
                     std::to_string(std::numeric_limits<T>::min()) + ".." +
                     std::to_string(std::numeric_limits<T>::max()) + ")");
        return false;
      }
    }
    c.add(n, name + " has an invalid value '" + text + "'");
    return false;
  }
}

/// One entry of `faults:` (see FaultSpec).
FaultSpec fault_from(Ctx& c, const YAML::Node& f, int vehicles, bool federated) {
  FaultSpec spec;
  YAML::Emitter e;
  e << YAML::Flow << f;
  spec.text = e.c_str();
  if (!f.IsMap()) {
    c.add(f, "a fault must be a mapping such as {at: 0.4, kill: vehicle/2}");
    return spec;
  }
  check_keys(c, f, "fault", {"at", "at_s", "kill", "restart_after_s", "loss", "partition", "for_s", "rate_kbps"});
  const int kinds = f["kill"].IsDefined() + f["loss"].IsDefined() + f["partition"].IsDefined() +
                    f["rate_kbps"].IsDefined();
  if (kinds != 1) {
    c.add(f, "fault " + spec.text + ": give exactly one of kill, loss, partition, rate_kbps");
    return spec;
  }
  get(c, f, "at", &spec.at, "fault");
  get(c, f, "at_s", &spec.at_s, "fault");
  if (f["at"].IsDefined() && f["at_s"].IsDefined()) c.add(f, "fault " + spec.text + ": give at or at_s, not both");
  if (f["at"].IsDefined() && !(spec.at >= 0.0 && spec.at <= 1.0))
    c.add(f["at"], "fault.at is a fraction of the mission in [0, 1]");
  if (f["at_s"].IsDefined() && !(spec.at_s >= 0.0 && spec.at_s <= 86400.0))
    c.add(f["at_s"], "fault.at_s must be in [0, 86400] seconds");
  auto target = [&](const char* key) {
    std::string who;
    get(c, f, key, &who, "fault");
    if (!parse_address(who, &spec.target)) {
      c.add(f[key], std::string("fault.") + key + " must be server, node/K or vehicle/N, not '" + who + "'");
      return;
    }
    const int id = spec.target.id;
    if (spec.target.role == RoleKind::kVehicle && id >= vehicles)
      c.add(f[key], "fault: no " + who + " in a fleet of " + std::to_string(vehicles));
    if (spec.target.role == RoleKind::kNode && (!federated || id >= vehicles))
      c.add(f[key], "fault: no " + who + (federated ? " (zones 0.." + std::to_string(vehicles - 1) + ")"
                                                     : " (a centralized mission has no zone nodes)"));
    if (!f["at"].IsDefined() && !f["at_s"].IsDefined()) c.add(f, "fault " + spec.text + ": needs at or at_s");
  };
  if (f["kill"].IsDefined()) {
    spec.kind = FaultSpec::Kind::kKill;
    target("kill");
    if (get(c, f, "restart_after_s", &spec.restart_after_s, "fault") &&
        !(spec.restart_after_s >= 0.0 && spec.restart_after_s <= 3600.0))
      c.add(f["restart_after_s"], "fault.restart_after_s must be in [0, 3600] seconds");
  } else if (f["partition"].IsDefined()) {
    spec.kind = FaultSpec::Kind::kPartition;
    target("partition");
    if (!get(c, f, "for_s", &spec.for_s, "fault") || !(spec.for_s > 0.0 && spec.for_s <= 3600.0))
      c.add(f, "fault " + spec.text + ": a partition needs for_s in (0, 3600] seconds");
  } else if (f["rate_kbps"].IsDefined()) {
    spec.kind = FaultSpec::Kind::kRate;
    if (!get(c, f, "rate_kbps", &spec.rate_kbps, "fault") || !(spec.rate_kbps >= 8.0 && spec.rate_kbps <= 1e6))
      c.add(f, "fault " + spec.text + ": rate_kbps must be in [8, 1000000] kbit/s");
  } else {
    spec.kind = FaultSpec::Kind::kLoss;
    if (!get(c, f, "loss", &spec.loss, "fault") || !(spec.loss > 0.0 && spec.loss < 1.0))
      c.add(f, "fault " + spec.text + ": loss is a drop probability in (0, 1)");
  }
  if (f["restart_after_s"].IsDefined() && spec.kind != FaultSpec::Kind::kKill)
    c.add(f["restart_after_s"], "fault.restart_after_s goes with kill");
  if (f["for_s"].IsDefined() && spec.kind != FaultSpec::Kind::kPartition)
    c.add(f["for_s"], "fault.for_s goes with partition");
  return spec;
}
}  // namespace

FaultSpec parse_fault(const std::string& text, int vehicles, bool federated) {
  YAML::Node n;
  try {
    n = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw std::runtime_error("--fault '" + text + "': invalid YAML: " + e.msg);
  }
  Ctx c{"--fault '" + text + "'", {}};
  check_duplicates(c, n, "");
  FaultSpec f = fault_from(c, n, vehicles, federated);
  if (!c.problems.empty()) throw std::runtime_error(join_lines(c.problems));
  return f;
}

/// One ground truth (`truth:`, or a parameter's) at `t`, reported as `w`.
void parse_truth(Ctx& c, const YAML::Node& t, const std::string& w, const std::filesystem::path& base, int vehicles,
                 TruthSpec& ts) {
  const bool is_map =
      check_keys(c, t, w, {"peaks", "generate", "grid", "file", "seed_line", "drift"});
  // Moving pollution: the peaks of a Shekel truth drift (truth.drift, or truth.generate.drift).
  auto read_drift = [&](const YAML::Node& d, const std::string& where) {
    if (!d.IsDefined()) return;
    if (!check_keys(c, d, where, {"speed_mps", "heading_deg"})) return;
    if (!d["speed_mps"].IsDefined()) c.add(d, where + " needs speed_mps");
    get(c, d, "speed_mps", &ts.drift.speed_mps, where);
    get(c, d, "heading_deg", &ts.drift.heading_deg, where);
    if (!(ts.drift.speed_mps >= 0) || !std::isfinite(ts.drift.speed_mps))
      c.add(d["speed_mps"], where + ".speed_mps must be a number >= 0");
    if (!std::isfinite(ts.drift.heading_deg)) c.add(d["heading_deg"], where + ".heading_deg must be a number");
  };
  if (is_map) {
    read_drift(t["drift"], w + ".drift");
    if (t["generate"].IsDefined() && t["generate"].IsMap()) read_drift(t["generate"]["drift"], w + ".generate.drift");
    if (t["drift"].IsDefined() && t["generate"].IsDefined() && t["generate"]["drift"].IsDefined())
      c.add(t, "'" + w + "' has two drifts (" + w + ".drift and " + w + ".generate.drift): give one");
    if (t["grid"].IsDefined() && t["drift"].IsDefined())
      c.add(t["drift"], w + ".drift needs a Shekel truth (peaks, generate or file), not a grid");
  }
  int sources = 0;
  for (const char* k : {"peaks", "generate", "grid", "file"})
    sources += is_map && t[k].IsDefined();
  if (sources > 1) c.add(t, "'" + w + "' needs exactly one of peaks, generate, grid, file");
  if (!is_map) {
    // reported by check_keys
  } else if (t["peaks"].IsDefined()) {
    if (!t["peaks"].IsSequence() || t["peaks"].size() == 0)
      c.add(t["peaks"], "'" + w + ".peaks' must be a non-empty list of {x, y, c}");
    for (const auto& p : t["peaks"]) {
      ShekelPeak k;
      if (!get(c, p, "x", &k.x) || !get(c, p, "y", &k.y) || !get(c, p, "c", &k.c) || !(k.c > 0))
        c.add(p, "each peak needs numeric x, y (cells) and c > 0");
      else ts.peaks.push_back(k);
    }
  } else if (t["generate"].IsDefined()) {
    check_keys(c, t["generate"], w + ".generate", {"seed", "scale", "drift"});
    std::uint64_t seed = 1;
    get(c, t["generate"], "seed", &seed, w + ".generate");
    ts.seed = seed;
    if (get(c, t["generate"], "scale", &ts.scale, w + ".generate") && !(ts.scale > 0))
      c.add(t["generate"]["scale"], w + ".generate.scale must be > 0");
  } else if (t["grid"].IsDefined()) {
    std::string g;
    get(c, t, "grid", &g, w);
    ts.grid_path = std::filesystem::path(g).is_absolute() ? g : (base / g).string();
  } else if (t["file"].IsDefined()) {
    std::string f;
    get(c, t, "file", &f, w);
    std::uint64_t want = 0;
    get(c, t, "seed_line", &want, w);
    const std::string path = std::filesystem::path(f).is_absolute() ? f : (base / f).string();
    try {
      for (const auto& r : load_truths_jsonl(path))
        if (r.vehicles == vehicles && (want == 0 || r.seed == want)) {
          ts.peaks = r.peaks;
          ts.file_seed = r.seed;
          break;
        }
      if (ts.peaks.empty()) c.add(t, "no ground truth for " + std::to_string(vehicles) + " vehicles in " + path);
    } catch (const std::exception& e) {
      c.add(t, e.what());
    }
  } else {
    c.add(t, "'" + w + "' needs one of peaks, generate, grid, file");
  }
}

void set_first_truth(Scenario& s, const TruthSpec& t) {
  s.peaks = t.peaks;
  s.truth_seed = t.seed;
  s.truth_file_seed = t.file_seed;
  s.truth_scale = t.scale;
  s.truth_grid_path = t.grid_path;
  s.truth_drift = t.drift;
}

Scenario parse_scenario(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw std::runtime_error(source + ":" + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg);
  }
  Ctx c{source, {}};
  Scenario s;
  s.path = source;
  if (!root.IsMap()) throw std::runtime_error(source + ": a scenario must be a YAML mapping");
  check_duplicates(c, root, "");
  if (!c.problems.empty()) throw std::runtime_error(join_lines(c.problems));
  check_keys(c, root, "the scenario",
             {"name", "description", "map", "cell_size_m", "vehicles", "planner", "profile",
              "distances_km", "truth", "parameters", "seed", "starts", "clock", "dds", "protocol", "topology", "mission", "model", "faults",
              "sensor"});
  get(c, root, "name", &s.name);
  if (s.name.empty()) s.name = std::filesystem::path(source).stem().string();
  std::string map;
  if (!get(c, root, "map", &map)) c.add(root, "missing 'map' (path to a .geojson outline or .csv grid)");
  const auto base = std::filesystem::path(source).parent_path();
  s.map_path = map.empty() ? "" : (std::filesystem::path(map).is_absolute() ? map : (base / map).string());
  get(c, root, "cell_size_m", &s.cell_size_m);
  if (!(s.cell_size_m > 0)) c.add(root["cell_size_m"], "'cell_size_m' must be > 0");
  int vehicles = 4;
  get(c, root, "vehicles", &vehicles);
  if (vehicles < 1 || vehicles > 64) c.add(root["vehicles"], "'vehicles' must be in 1..64");
  std::string planner = "aquafel_federated", profile = "reference";
  get(c, root, "planner", &planner);
  get(c, root, "profile", &profile);
  Planner pl = Planner::kAquafelFederated;
  Profile pr = Profile::kReference;
  if (!parse_planner(planner, &pl))
    c.add(root["planner"], "unknown planner '" + planner +
                               "' (lawnmower, classic_pso, egpso_explore, egpso_exploit, "
                               "epsilon_greedy, aquafel_federated, aquafel_centralized)");
  if (!parse_profile(profile, &pr))
    c.add(root["profile"], "unknown profile '" + profile + "' (reference, paper, improved)");
  const double km = cells_per_km(s.cell_size_m);
  // The lake length for the zone radius: the shorter side of the grid (10 km for Ypacarai).
  s.mission = make_mission(pl, pr, std::max(1, vehicles), 100.0);
  double expl_km = 10.0, total_km = 20.0;
  if (root["distances_km"].IsDefined()) {
    const auto d = root["distances_km"];
    if (check_keys(c, d, "distances_km", {"exploration", "total"})) {
      // Out of bounds is reported here and the default kept, so validate() does not repeat it.
      double v = 0;
      if (get(c, d, "total", &v, "distances_km")) {
        if (v > 0 && v <= kMaxDistanceKm)
          total_km = v;
        else
          c.add(d["total"], "'distances_km.total' must be in (0, " +
                                std::to_string(int(kMaxDistanceKm)) + "] km, not " +
                                d["total"].Scalar());
      }
      if (get(c, d, "exploration", &v, "distances_km")) {
        if (!s.mission.two_phase() || (v > 0 && v < total_km))
          expl_km = v;
        else
          c.add(d["exploration"],
                "'distances_km.exploration' must be > 0 and < distances_km.total, not " +
                    d["exploration"].Scalar());
      }
    }
  }
  s.mission.total_distance = total_km * km;
  s.mission.exploration_distance = s.mission.two_phase() ? expl_km * km : s.mission.total_distance;
  std::uint64_t seed = 1;
  if (get(c, root, "seed", &seed)) s.mission.seed = seed;
  if (root["starts"].IsDefined()) {
    const auto st = root["starts"];
    if (!st.IsSequence()) c.add(st, "'starts' must be a list of [x, y] cell positions");
    else
      for (const auto& p : st) {
        if (!p.IsSequence() || p.size() != 2) {
          c.add(p, "each start must be [x, y] in cells");
          continue;
        }
        try {
          s.mission.starts.push_back({p[0].as<double>(), p[1].as<double>()});
        } catch (const YAML::Exception&) {
          c.add(p, "start position is not a pair of numbers");
        }
      }
  }
  if (root["parameters"].IsDefined()) {
    // Several water parameters, each with its own truth: the first is the scenario's truth.
    const auto ps = root["parameters"];
    if (root["truth"].IsDefined()) c.add(root["truth"], "give the truth of each of 'parameters', not a top-level 'truth'");
    if (!ps.IsSequence() || ps.size() == 0 || ps.size() > 8) c.add(ps, "'parameters' must be a list of 1..8 {name, truth, range, weight, worse, field}");
    else
      for (std::size_t k = 0; k < ps.size(); ++k) {
        const auto p = ps[k];
        const std::string w = "parameters[" + std::to_string(k) + "]";
        if (!check_keys(c, p, w, {"name", "truth", "range", "weight", "worse", "field"})) continue;
        WaterParameter wp;
        if (!get(c, p, "name", &wp.name, w)) c.add(p, w + " needs a name");
        get(c, p, "weight", &wp.weight, w);
        std::vector<double> r;
        if (get(c, p, "range", &r, w)) {
          if (r.size() != 2 || !(r[0] < r[1])) c.add(p["range"], w + ".range must be [lo, hi] with lo < hi");
          else wp.lo = r[0], wp.hi = r[1];
        }
        std::string worse = "high";
        get(c, p, "worse", &worse, w);
        if (worse != "high" && worse != "low") c.add(p["worse"], w + ".worse must be high or low, not '" + worse + "'");
        wp.low_is_worse = worse == "low";
        s.mission.gp.parameters.push_back(wp);
        std::string field = wp.name;
        get(c, p, "field", &field, w);
        s.sensor_fields.push_back(field);
        TruthSpec ts;
        if (!p["truth"].IsDefined()) c.add(p, w + " needs a truth (peaks, generate, grid or file)");
        else parse_truth(c, p["truth"], w + ".truth", base, vehicles, ts);
        if (k == 0) set_first_truth(s, ts);
        else s.more_truths.push_back(ts);
      }
    for (const std::string& q : validate_parameters(s.mission.gp.parameters)) c.add(ps, q);
  } else if (!root["truth"].IsDefined()) {
    c.add(root, "missing 'truth' (peaks, generate or grid)");
  } else {
    TruthSpec ts;
    parse_truth(c, root["truth"], "truth", base, vehicles, ts);
    set_first_truth(s, ts);
  }
  if (root["clock"].IsDefined()) {
    const auto k = root["clock"];
    check_keys(c, k, "clock", {"mode", "time_scale", "speed_mps", "guidance_timeout_s"});
    std::string mode = "lockstep";
    get(c, k, "mode", &mode, "clock");
    if (mode == "lockstep") s.clock.mode = ClockMode::kLockStep;
    else if (mode == "realtime") s.clock.mode = ClockMode::kRealTime;
    else c.add(k["mode"], "clock.mode must be lockstep or realtime, not '" + mode + "'");
    get(c, k, "time_scale", &s.clock.time_scale, "clock");
    get(c, k, "speed_mps", &s.clock.speed_mps, "clock");
    get(c, k, "guidance_timeout_s", &s.clock.guidance_timeout_s, "clock");
    if (!(s.clock.time_scale > 0)) c.add(k["time_scale"], "clock.time_scale must be > 0");
    if (!(s.clock.speed_mps > 0)) c.add(k["speed_mps"], "clock.speed_mps must be > 0");
  }
  if (root["dds"].IsDefined()) {
    const auto d = root["dds"];
    check_keys(c, d, "dds", {"domain", "transport", "profiles_file", "security", "announcement_s", "heartbeat_ms", "pace_kbps", "ros2_names", "navsatfix"});
    get(c, d, "ros2_names", &s.dds.ros2_names, "dds");
    bool navsatfix = false;
    if (get(c, d, "navsatfix", &navsatfix, "dds")) s.dds.navsatfix = navsatfix;
    get(c, d, "announcement_s", &s.dds.announcement_s, "dds");
    if (!(s.dds.announcement_s >= 0.1 && s.dds.announcement_s <= 600))
      c.add(d["announcement_s"], "dds.announcement_s must be in 0.1..600 s");
    get(c, d, "heartbeat_ms", &s.dds.heartbeat_ms, "dds");
    if (s.dds.heartbeat_ms < 1 || s.dds.heartbeat_ms > 3000)
      c.add(d["heartbeat_ms"], "dds.heartbeat_ms must be in 1..3000 ms");
    get(c, d, "pace_kbps", &s.dds.pace_kbps, "dds");
    if (!(s.dds.pace_kbps == 0 || (s.dds.pace_kbps >= 8 && s.dds.pace_kbps <= 1e6)))
      c.add(d["pace_kbps"], "dds.pace_kbps must be 0 (off) or in 8..1000000 kbit/s");
    get(c, d, "domain", &s.dds.domain, "dds");
    std::string security;
    if (get(c, d, "security", &security, "dds")) {
      if (security == "on" || security == "true") s.dds.security = true;
      else if (security == "off" || security == "false") s.dds.security = false;
      else c.add(d["security"], "dds.security must be on or off (off: INSECURE, any participant is trusted), not '" + security + "'");
    }
    get(c, d, "transport", &s.dds.transport, "dds");
    get(c, d, "profiles_file", &s.dds.profiles_file, "dds");
    if (s.dds.domain < 0 || s.dds.domain > 232) c.add(d["domain"], "dds.domain must be in 0..232");
  }
  // At-plan costs far less wire (docs/benchmarks.md "Two topologies"), but in lock-step the nodes'
  // secured join then falls on the switch: at 20 % loss a node took over the join lease and its
  // zone was taken over (CI: lockstep_loss). So lock-step keeps at-start by default.
  s.nodes_at_plan = s.clock.mode == ClockMode::kRealTime;
  if (root["topology"].IsDefined()) {
    const auto topo = root["topology"];
    check_keys(c, topo, "topology", {"nodes", "placement"});
    std::string nodes, placement;
    if (get(c, topo, "nodes", &nodes, "topology")) {
      if (nodes == "at-plan") s.nodes_at_plan = true;
      else if (nodes == "at-start") s.nodes_at_plan = false;
      else c.add(topo["nodes"], "topology.nodes must be at-plan or at-start, not '" + nodes + "'");
    }
    if (get(c, topo, "placement", &placement, "topology")) {
      if (placement == "node-on-vehicle") s.node_on_vehicle = true;
      else if (placement != "node-per-zone")
        c.add(topo["placement"], "topology.placement must be node-per-zone or node-on-vehicle, not '" + placement + "'");
    }
    if (s.node_on_vehicle) {
      if (!nodes.empty() && !s.nodes_at_plan)
        c.add(topo["nodes"], "topology.placement node-on-vehicle needs nodes: at-plan (a node's boat is one of its "
                          "zone's vehicles, known from the plan)");
      s.nodes_at_plan = true;
    }
  }
  if (root["protocol"].IsDefined()) {
    const auto p = root["protocol"];
    check_keys(c, p, "protocol", {"heartbeat_s", "lease_s", "join_lease_s", "join_interval_s", "bye_s", "answer_s",
                                         "resend_s", "resend_max_s"});
    get(c, p, "heartbeat_s", &s.protocol.heartbeat_s, "protocol");
    get(c, p, "lease_s", &s.protocol.lease_s, "protocol");
    const bool join_lease = get(c, p, "join_lease_s", &s.protocol.join_lease_s, "protocol");
    get(c, p, "join_interval_s", &s.protocol.join_interval_s, "protocol");
    get(c, p, "bye_s", &s.protocol.bye_s, "protocol");
    get(c, p, "answer_s", &s.protocol.answer_s, "protocol");
    get(c, p, "resend_s", &s.protocol.resend_s, "protocol");
    get(c, p, "resend_max_s", &s.protocol.resend_max_s, "protocol");
    if (!join_lease) s.protocol.join_lease_s = std::max(s.protocol.join_lease_s, s.protocol.lease_s);
    for (const auto& problem : s.protocol.validate()) c.add(p, "protocol: " + problem);
  }
  // mission: and model: keys come from the parameter table (mission_params.hpp).
  for (const char* section : {"mission", "model"}) {
    const auto m = root[section];
    if (!m.IsDefined()) continue;
    if (!m.IsMap()) {
      c.add(m, std::string("'") + section + "' must be a mapping");
      continue;
    }
    for (const auto& kv : m) {
      const std::string key = kv.first.Scalar();
      const std::string name = std::string("'") + section + "." + key + "'";
      if (kv.second.IsNull()) {
        c.add(kv.first, name + " has no value (give one or leave the key out)");
        continue;
      }
      std::string value;
      if (kv.second.IsScalar()) {
        value = kv.second.Scalar();
      } else if (kv.second.IsSequence()) {
        for (std::size_t i = 0; i < kv.second.size(); ++i)
          value += (i ? "," : "") + (kv.second[i].IsScalar() ? kv.second[i].Scalar() : std::string("?"));
      } else {
        c.add(kv.second, name + " must be a value, not a mapping");
        continue;
      }
      std::string warning;
      const std::string problem = set_mission_param(s.mission, key, value, km, &warning, section);
      if (!problem.empty()) c.add(problem.rfind("unknown", 0) == 0 ? kv.first : kv.second, problem);
      if (!warning.empty()) {
        std::ostringstream w;
        w << source << ":" << kv.first.Mark().line + 1 << ": " << warning;
        s.warnings.push_back(w.str());
      }
      if (key == "zone_length_km") s.zone_length_given = true;
    }
  }
  if (root["sensor"].IsDefined()) {
    const auto n = root["sensor"];
    check_keys(c, n, "sensor", {"range", "payload_bytes"});
    if (get(c, n, "payload_bytes", &s.sample_payload_bytes, "sensor") &&
        (s.sample_payload_bytes < 0 || s.sample_payload_bytes > 4096))
      c.add(n["payload_bytes"], "sensor.payload_bytes must be in 0..4096");
    if (n.IsMap() && n["range"].IsDefined()) {
      std::vector<double> r;
      MissionConfig& mc = s.mission;
      if (get(c, n, "range", &r, "sensor") && r.size() == 2 && r[0] < r[1]) {
        mc.sensor_range_set = true;
        mc.sensor_range_lo = r[0];
        mc.sensor_range_hi = r[1];
      } else c.add(n["range"], "sensor.range must be [lo, hi] with lo < hi");
    }
  }
  if (root["faults"].IsDefined()) {
    const auto fl = root["faults"];
    if (!fl.IsSequence()) c.add(fl, "'faults' must be a list such as [{at: 0.4, kill: vehicle/2}]");
    else
      for (const auto& f : fl) s.faults.push_back(fault_from(c, f, s.mission.vehicles, s.mission.federated()));
  }
  for (const auto& p : s.mission.validate()) c.add(root, p);
  if (!c.problems.empty()) throw std::runtime_error(join_lines(c.problems));
  return s;
}

Scenario load_scenario(const std::string& path) { return parse_scenario(read_file(path), path); }

LakeMap scenario_map(const Scenario& s) { return load_map(s.map_path, s.cell_size_m); }

MissionConfig scenario_mission(const Scenario& s, const LakeMap& map) {
  MissionConfig m = s.mission;
  if (!s.zone_length_given) m.zones.length_cells = default_zone_length_cells(map);
  const std::string too_big = dense_gp_capacity_problem(map.num_water(), m);
  if (!too_big.empty()) throw std::runtime_error(s.path + ": map " + s.map_path + ": " + too_big);
  return m;
}

Vec2 truth_drift(const Scenario& s) {
  return drift_velocity(s.truth_drift.speed_mps, s.truth_drift.heading_deg, s.clock.speed_mps);
}

namespace {
GroundTruth truth_of(const Scenario& s, const TruthSpec& t, const LakeMap& map) {
  const Vec2 drift = drift_velocity(t.drift.speed_mps, t.drift.heading_deg, s.clock.speed_mps);
  if (!t.grid_path.empty()) return load_truth_grid_csv(t.grid_path, map);
  if (t.seed) {
    TruthGeneratorConfig g;
    g.vehicles = s.mission.vehicles;
    g.seed = *t.seed;
    g.peaks_up_to_fleet_size = s.mission.profile == Profile::kPaper;
    g.c_min *= t.scale * t.scale;
    g.c_max *= t.scale * t.scale;
    g.inlet_radius *= t.scale;
    return shekel_truth(map, generate_peaks(map, g), drift);
  }
  return shekel_truth(map, t.peaks, drift);
}
}  // namespace

GroundTruth scenario_truth(const Scenario& s, const LakeMap& map) {
  TruthSpec first;
  first.peaks = s.peaks;
  first.seed = s.truth_seed;
  first.scale = s.truth_scale;
  first.grid_path = s.truth_grid_path;
  first.drift = s.truth_drift;
  return truth_of(s, first, map);
}

std::vector<GroundTruth> scenario_truths(const Scenario& s, const LakeMap& map) {
  std::vector<GroundTruth> out{scenario_truth(s, map)};
  for (const TruthSpec& t : s.more_truths) out.push_back(truth_of(s, t, map));
  return out;
}

}  // namespace aquafel::io
