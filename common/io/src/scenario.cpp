#include "aquafel/io/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>

#include "aquafel/io/formats.hpp"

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

void check_keys(Ctx& c, const YAML::Node& map, const std::string& where,
                const std::set<std::string>& allowed) {
  if (!map.IsMap()) {
    c.add(map, where + " must be a mapping");
    return;
  }
  for (const auto& kv : map) {
    const std::string k = kv.first.as<std::string>();
    if (!allowed.count(k)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      c.add(kv.first, "unknown key '" + k + "' in " + where + " (allowed: " + list + ")");
    }
  }
}

template <typename T>
bool get(Ctx& c, const YAML::Node& parent, const std::string& key, T* out) {
  const YAML::Node n = parent[key];
  if (!n.IsDefined() || n.IsNull()) return false;
  try {
    *out = n.as<T>();
    return true;
  } catch (const YAML::Exception&) {
    c.add(n, "'" + key + "' has an invalid value '" + (n.IsScalar() ? n.Scalar() : "...") + "'");
    return false;
  }
}
}  // namespace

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
  check_keys(c, root, "the scenario",
             {"name", "description", "map", "cell_size_m", "vehicles", "planner", "profile",
              "distances_km", "truth", "seed", "starts", "clock", "dds", "mission", "model"});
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
  const double km = 1000.0 / s.cell_size_m;
  // The lake length for the zone radius: the shorter side of the grid (10 km for Ypacarai).
  s.mission = make_mission(pl, pr, std::max(1, vehicles), 100.0);
  double expl_km = 10.0, total_km = 20.0;
  if (root["distances_km"].IsDefined()) {
    const auto d = root["distances_km"];
    check_keys(c, d, "distances_km", {"exploration", "total"});
    get(c, d, "exploration", &expl_km);
    get(c, d, "total", &total_km);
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
  const auto t = root["truth"];
  if (!t.IsDefined()) {
    c.add(root, "missing 'truth' (peaks, generate or grid)");
  } else {
    check_keys(c, t, "truth", {"peaks", "generate", "grid", "file", "seed_line"});
    if (t["peaks"].IsDefined()) {
      for (const auto& p : t["peaks"]) {
        ShekelPeak k;
        if (!get(c, p, "x", &k.x) || !get(c, p, "y", &k.y) || !get(c, p, "c", &k.c) || !(k.c > 0))
          c.add(p, "each peak needs numeric x, y (cells) and c > 0");
        else s.peaks.push_back(k);
      }
    } else if (t["generate"].IsDefined()) {
      check_keys(c, t["generate"], "truth.generate", {"seed"});
      std::uint64_t ts = 1;
      get(c, t["generate"], "seed", &ts);
      s.truth_seed = ts;
    } else if (t["grid"].IsDefined()) {
      std::string g;
      get(c, t, "grid", &g);
      s.truth_grid_path = std::filesystem::path(g).is_absolute() ? g : (base / g).string();
    } else if (t["file"].IsDefined()) {
      std::string f;
      get(c, t, "file", &f);
      std::uint64_t want = 0;
      get(c, t, "seed_line", &want);
      const std::string path = std::filesystem::path(f).is_absolute() ? f : (base / f).string();
      try {
        for (const auto& r : load_truths_jsonl(path))
          if (r.vehicles == vehicles && (want == 0 || r.seed == want)) {
            s.peaks = r.peaks;
            break;
          }
        if (s.peaks.empty()) c.add(t, "no ground truth for " + std::to_string(vehicles) + " vehicles in " + path);
      } catch (const std::exception& e) {
        c.add(t, e.what());
      }
    } else {
      c.add(t, "'truth' needs one of peaks, generate, grid, file");
    }
  }
  if (root["clock"].IsDefined()) {
    const auto k = root["clock"];
    check_keys(c, k, "clock", {"mode", "time_scale", "speed_mps", "guidance_timeout_s"});
    std::string mode = "lockstep";
    get(c, k, "mode", &mode);
    if (mode == "lockstep") s.clock.mode = ClockMode::kLockStep;
    else if (mode == "realtime") s.clock.mode = ClockMode::kRealTime;
    else c.add(k["mode"], "clock.mode must be lockstep or realtime, not '" + mode + "'");
    get(c, k, "time_scale", &s.clock.time_scale);
    get(c, k, "speed_mps", &s.clock.speed_mps);
    get(c, k, "guidance_timeout_s", &s.clock.guidance_timeout_s);
    if (!(s.clock.time_scale > 0)) c.add(k["time_scale"], "clock.time_scale must be > 0");
    if (!(s.clock.speed_mps > 0)) c.add(k["speed_mps"], "clock.speed_mps must be > 0");
  }
  if (root["dds"].IsDefined()) {
    const auto d = root["dds"];
    check_keys(c, d, "dds", {"domain", "transport", "profiles_file"});
    get(c, d, "domain", &s.dds.domain);
    get(c, d, "transport", &s.dds.transport);
    get(c, d, "profiles_file", &s.dds.profiles_file);
    if (s.dds.domain < 0 || s.dds.domain > 232) c.add(d["domain"], "dds.domain must be in 0..232");
  }
  if (root["mission"].IsDefined()) {
    const auto m = root["mission"];
    check_keys(c, m, "mission",
               {"lambda", "vmax", "inertia", "check_interval_km", "fusion", "zone_threshold",
                "zone_length_km", "length_scale", "length_scale_bounds", "noise"});
    MissionConfig& mc = s.mission;
    get(c, m, "lambda", &mc.lambda);
    get(c, m, "vmax", &mc.vmax);
    get(c, m, "inertia", &mc.inertia);
    double ci = mc.check_interval / km;
    if (get(c, m, "check_interval_km", &ci)) mc.check_interval = ci * km;
    std::string fusion;
    if (get(c, m, "fusion", &fusion) && !parse_fusion_mode(fusion, &mc.fusion))
      c.add(m["fusion"], "mission.fusion must be replace, bcm or rbcm");
    get(c, m, "zone_threshold", &mc.zones.threshold_fraction);
    double zl = 0;
    if (get(c, m, "zone_length_km", &zl)) {
      mc.zones.length_cells = zl * km;
      s.zone_length_given = true;
    }
    get(c, m, "length_scale", &mc.gp.length_scale);
    if (m["length_scale_bounds"].IsDefined()) {
      std::vector<double> b;
      if (get(c, m, "length_scale_bounds", &b) && b.size() == 2) {
        mc.gp.length_scale_min = b[0];
        mc.gp.length_scale_max = b[1];
      } else c.add(m["length_scale_bounds"], "length_scale_bounds must be [min, max]");
    }
    get(c, m, "noise", &mc.gp.noise);
  }
  if (root["model"].IsDefined()) {  // model: {backend: dense | gmrf}
    check_keys(c, root["model"], "model", {"backend"});
    std::string b;
    if (get(c, root["model"], "backend", &b) && !parse_gp_backend(b, &s.mission.gp.backend))
      c.add(root["model"]["backend"], "model.backend must be dense or gmrf, not '" + b + "'");
  }
  for (const auto& p : s.mission.validate()) c.add(root, p);
  if (!c.problems.empty()) {
    std::string all;
    for (const auto& p : c.problems) all += (all.empty() ? "" : "\n") + p;
    throw std::runtime_error(all);
  }
  return s;
}

Scenario load_scenario(const std::string& path) { return parse_scenario(read_file(path), path); }

LakeMap scenario_map(const Scenario& s) { return load_map(s.map_path, s.cell_size_m); }

MissionConfig scenario_mission(const Scenario& s, const LakeMap& map) {
  MissionConfig m = s.mission;
  if (!s.zone_length_given) m.zones.length_cells = std::min(map.width(), map.height());
  return m;
}

GroundTruth scenario_truth(const Scenario& s, const LakeMap& map) {
  if (!s.truth_grid_path.empty()) return load_truth_grid_csv(s.truth_grid_path, map);
  if (s.truth_seed) {
    TruthGeneratorConfig g;
    g.vehicles = s.mission.vehicles;
    g.seed = *s.truth_seed;
    g.peaks_up_to_fleet_size = s.mission.profile == Profile::kPaper;
    return shekel_truth(map, generate_peaks(map, g));
  }
  return shekel_truth(map, s.peaks);
}

}  // namespace aquafel::io
