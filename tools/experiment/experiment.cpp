#include "experiment/experiment.hpp"

#include "aquafel/io/mission_params.hpp"

#include <atomic>
#include <cstdlib>
#include <exception>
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

std::vector<GroundTruth> parameter_truths(const LakeMap& map, const ExperimentSpec& spec, const io::TruthRecord& record) {
  std::vector<const io::TruthRecord*> usable;
  std::size_t at = 0;
  for (const auto& t : spec.truths)
    if (t.vehicles == spec.vehicles) {
      if (&t == &record) at = usable.size();
      usable.push_back(&t);
    }
  if (static_cast<int>(usable.size()) < spec.parameters)
    throw std::invalid_argument("--parameters " + std::to_string(spec.parameters) + " needs as many ground truths for " +
                                std::to_string(spec.vehicles) + " vehicles; there are " + std::to_string(usable.size()));
  std::vector<GroundTruth> out;
  for (int k = 0; k < spec.parameters; ++k)
    out.push_back(shekel_truth(map, usable[(at + static_cast<std::size_t>(k)) % usable.size()]->peaks, spec.drift));
  return out;
}

std::vector<WaterParameter> unit_parameters(int k) {
  std::vector<WaterParameter> out;
  for (int i = 0; k > 1 && i < k; ++i) {
    WaterParameter p;
    p.name = "p" + std::to_string(i);
    out.push_back(p);
  }
  return out;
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
  std::exception_ptr failed;  // the first run that threw, rethrown here once the workers stop
  auto worker = [&]() {
    for (;;) {
      const std::size_t i = next++;
      if (i >= jobs.size()) return;
      try {
      const Job& j = jobs[i];
      const std::vector<GroundTruth> truths = parameter_truths(map, spec, *j.truth);
      const bool several = spec.parameters > 1 && spec.single_parameter < 0;
      const GroundTruth& truth = truths.at(spec.single_parameter < 0 ? 0 : static_cast<std::size_t>(spec.single_parameter));
      const std::uint64_t run_seed = j.truth->seed + 1000003ULL * std::uint64_t(j.repeat);
      MissionConfig m = mission_for(spec, j.planner, run_seed, j.exploration_km, map);
      if (several) m.gp.parameters = unit_parameters(spec.parameters);
      const auto t0 = std::chrono::steady_clock::now();
      RunResult r = several ? simulate(map, truth_pointers(truths), m) : simulate(map, truth, m);
      const auto t1 = std::chrono::steady_clock::now();
      RunRecord& rec = out[i];
      rec.planner = j.planner;
      rec.seed = j.truth->seed;
      rec.run_seed = run_seed;
      rec.exploration_km = j.exploration_km;
      rec.metrics = score(map, truth, m, r);
      if (several)
        for (int k = 0; k < spec.parameters; ++k) rec.per_parameter.push_back(score_parameter(map, truths[k], m, r, k));
      rec.wall_s = std::chrono::duration<double>(t1 - t0).count();
      rec.result = std::move(r);
      std::lock_guard<std::mutex> lock(mu);
      ++done;
      if (progress)
        progress(done, int(jobs.size()),
                 std::string(to_string(j.planner)) + " seed " + std::to_string(j.truth->seed));
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!failed) failed = std::current_exception();
        next = jobs.size();
        return;
      }
    }
  };
  const int n = std::max(1, std::min<int>(spec.threads, int(jobs.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (failed) std::rethrow_exception(failed);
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
