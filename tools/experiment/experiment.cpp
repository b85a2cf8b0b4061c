#include "experiment/experiment.hpp"

#include <atomic>
#include <cstdlib>
#include <chrono>
#include <mutex>
#include <thread>

namespace aquafel::tools {

std::string apply_override(MissionConfig& m, const std::string& key, const std::string& value) {
  char* end = nullptr;
  const double x = std::strtod(value.c_str(), &end);
  const bool num = !value.empty() && *end == '\0';
  auto need_num = [&]() { return num ? std::string() : key + ": '" + value + "' is not a number"; };
  if (key == "fusion") return parse_fusion_mode(value, &m.fusion) ? "" : "fusion: replace, bcm or rbcm";
  if (key == "projection") {
    if (value == "row_shift") m.projection.mode = ProjectionMode::kRowShift;
    else if (value == "nearest_safe") m.projection.mode = ProjectionMode::kNearestSafe;
    else return "projection: row_shift or nearest_safe";
    return "";
  }
  if (key == "model_encoding")
    return parse_model_coding(value, &m.model_coding)
               ? ""
               : "model_encoding: f32, f16, q8, q8-delta or f64, optionally with +deflate (q8+deflate)";
  if (key == "backend") return parse_gp_backend(value, &m.gp.backend) ? "" : "backend: dense or gmrf";
  if (!num) return need_num();
  if (key == "lambda") m.lambda = x;
  else if (key == "zone_models_whole_lake") m.zone_models_whole_lake = x != 0;
  else if (key == "zone_memory") m.zone_memory = x != 0;
  else if (key == "fleet_stream") m.fleet_stream = x != 0;
  else if (key == "safe_targets") m.targets_in_safe_area = x != 0;
  else if (key == "spread_targets") m.spread_uncertainty_targets = x != 0;
  else if (key == "target_separation") m.target_separation = x;
  else if (key == "margin") m.projection.margin = int(x);
  else if (key == "check_interval") m.check_interval = x;
  else if (key == "stuck_leader_stop") m.stuck_leader_stop = x != 0;
  else if (key == "clip_to_budget") m.clip_to_budget = x != 0;
  else if (key == "vmax") m.vmax = x;
  else if (key == "inertia") m.inertia = x;
  else if (key == "c4") m.exploit.c4 = x;
  else if (key == "length_scale_max") m.gp.length_scale_max = m.gp.length_scale = x;
  else if (key == "gmrf_alpha") m.gp.gmrf_alpha = int(x);
  else if (key == "gmrf_range_max") m.gp.gmrf_range_max = x;
  else if (key == "gmrf_mesh_spacing") m.gp.gmrf_mesh_spacing = int(x);
  else if (key == "gmrf_max_nodes") m.gp.gmrf_max_nodes = int(x);
  else if (key == "gmrf_refit_growth") m.gp.gmrf_refit_growth = x;
  else return "unknown parameter '" + key + "'";
  return "";
}

MissionConfig mission_for(const ExperimentSpec& spec, Planner planner, std::uint64_t seed,
                          double exploration_km, const LakeMap& map) {
  const double km = 1000.0 / map.cell_size_m();  // cells per km
  const double length = std::min(map.width(), map.height());
  MissionConfig m = make_mission(planner, spec.profile, spec.vehicles, length);
  m.total_distance = spec.total_km * km;
  m.exploration_distance = m.two_phase() ? exploration_km * km : m.total_distance;
  m.seed = seed;
  for (double c : spec.checkpoints_km) m.checkpoints.push_back(c * km);
  if (spec.customise) spec.customise(m);
  return m;
}

namespace {
struct Job {
  Planner planner;
  const io::TruthRecord* truth;
  double exploration_km;
  int repeat;
};

std::vector<RunRecord> run_jobs(const LakeMap& map, const ExperimentSpec& spec,
                                const std::vector<Job>& jobs,
                                const std::function<void(int, int, const std::string&)>& progress) {
  std::vector<RunRecord> out(jobs.size());
  std::atomic<std::size_t> next{0};
  std::mutex mu;
  int done = 0;
  auto worker = [&]() {
    for (;;) {
      const std::size_t i = next++;
      if (i >= jobs.size()) return;
      const Job& j = jobs[i];
      const GroundTruth truth = shekel_truth(map, j.truth->peaks);
      const std::uint64_t run_seed = j.truth->seed + 1000003ULL * std::uint64_t(j.repeat);
      const MissionConfig m = mission_for(spec, j.planner, run_seed, j.exploration_km, map);
      const auto t0 = std::chrono::steady_clock::now();
      RunResult r = simulate(map, truth, m);
      const auto t1 = std::chrono::steady_clock::now();
      RunRecord& rec = out[i];
      rec.planner = j.planner;
      rec.seed = j.truth->seed;
      rec.run_seed = run_seed;
      rec.exploration_km = j.exploration_km;
      rec.metrics = score(map, truth, m, r);
      rec.wall_s = std::chrono::duration<double>(t1 - t0).count();
      rec.result = std::move(r);
      std::lock_guard<std::mutex> lock(mu);
      ++done;
      if (progress)
        progress(done, int(jobs.size()),
                 std::string(to_string(j.planner)) + " seed " + std::to_string(j.truth->seed));
    }
  };
  const int n = std::max(1, std::min<int>(spec.threads, int(jobs.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  return out;
}
}  // namespace

std::vector<RunRecord> run_experiment(
    const LakeMap& map, const ExperimentSpec& spec,
    const std::function<void(int, int, const std::string&)>& progress) {
  std::vector<Job> jobs;
  for (Planner p : spec.planners)
    for (const auto& t : spec.truths)
      if (t.vehicles == spec.vehicles)
        for (int k = 0; k < spec.repeats; ++k) jobs.push_back({p, &t, spec.exploration_km, k});
  return run_jobs(map, spec, jobs, progress);
}

std::vector<RunRecord> run_sweep(const LakeMap& map, const ExperimentSpec& spec, Planner planner,
                                 const std::vector<double>& exploration_km,
                                 const std::function<void(int, int, const std::string&)>& progress) {
  std::vector<Job> jobs;
  for (double d : exploration_km)
    for (const auto& t : spec.truths)
      if (t.vehicles == spec.vehicles)
        for (int k = 0; k < spec.repeats; ++k) jobs.push_back({planner, &t, d, k});
  return run_jobs(map, spec, jobs, progress);
}

}  // namespace aquafel::tools
