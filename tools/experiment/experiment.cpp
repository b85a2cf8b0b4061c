#include "experiment/experiment.hpp"

#include "aquafel/io/mission_params.hpp"

#include <atomic>
#include <cstdlib>
#include <chrono>
#include <mutex>
#include <thread>

namespace aquafel::tools {

std::string check_override(const std::string& key, const std::string& value, std::string* warning) {
  MissionConfig probe;
  return io::set_mission_param(probe, key, value, io::cells_per_km(100.0), warning);
}

std::string set_option_help() {
  return "override a mission parameter after the profile (repeatable); the keys are the scenario's mission: "
         "and model: keys (docs/profiles.md):\n" +
         io::mission_params_help();
}

MissionConfig mission_for(const ExperimentSpec& spec, Planner planner, std::uint64_t seed,
                          double exploration_km, const LakeMap& map) {
  const double km = io::cells_per_km(map.cell_size_m());
  MissionConfig m = make_mission(planner, spec.profile, spec.vehicles, io::default_zone_length_cells(map));
  m.total_distance = spec.total_km * km;
  m.exploration_distance = m.two_phase() ? exploration_km * km : m.total_distance;
  m.seed = seed;
  for (double c : spec.checkpoints_km) m.checkpoints.push_back(c * km);
  for (const auto& [k, v] : spec.overrides) {
    const std::string problem = io::set_mission_param(m, k, v, km);
    if (!problem.empty()) throw std::invalid_argument("--set " + k + "=" + v + ": " + problem);
  }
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
      const GroundTruth truth = shekel_truth(map, j.truth->peaks, spec.drift);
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
