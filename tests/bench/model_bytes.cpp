// Compact zone models (issue 10 goal 4): for each model encoding, the AquaFeL federated mission
// in-process (the in-memory bus, as aquafel-experiment runs it) on the given ground truths, the
// lake MSE of the final map, and the serialized ModelGrid bytes (CDR, as DDS sends them) of every
// zone node's final model, raw and deflated (deflate is lossless: the same run gives both).
//
// Usage: aquafel_model_bytes --map GRID.csv --truths TRUTHS.jsonl --vehicles V --profile P
//        [--encodings f32,f16,q8,q8-delta] [--threads 2]
// Prints one line per (encoding, truth) and a summary per encoding.
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "aquafel/core/bus.hpp"
#include "aquafel/core/node_role.hpp"
#include "aquafel/core/protocol.hpp"
#include "aquafel/core/server_role.hpp"
#include "aquafel/core/simulator.hpp"
#include "aquafel/dds/convert.hpp"
#include "aquafel/io/formats.hpp"
#include "aquafel_idl/modelPubSubTypes.h"
#include "experiment/experiment.hpp"

namespace {
using namespace aquafel;

struct Outcome {
  double mse_lake = 0;
  long bytes = 0, bytes_deflated = 0;  ///< all zone models of the run
  int models = 0, cells = 0;
};

std::uint32_t serialized_size(aquafel_idl::ModelGrid g) {
  aquafel_idl::ModelGridPubSubType t;
  return t.getSerializedSizeProvider(&g)();
}

Outcome run_one(const LakeMap& map, const GroundTruth& truth, const MissionConfig& config) {
  WaterKeeper keeper(map, config.projection);
  TruthSensor sensor(truth);
  InMemoryBus bus(config.seed);
  ServerRole* server = nullptr;
  MissionRoleHooks hooks;
  hooks.server = [&](ServerRole& s) { server = &s; };
  add_mission_roles(bus, map, config, keeper, sensor, ProtocolConfig{}, hooks);
  bus.run(kNever);
  Outcome o;
  const RunResult r = server->result();
  o.mse_lake = score(map, truth, config, r).mse_lake;
  for (int k = 0; k < config.vehicles; ++k) {
    auto* n = dynamic_cast<NodeRole*>(bus.role({RoleKind::kNode, k}));
    if (!n || !n->active()) continue;
    const ZoneModel z = n->model();  // what the node sent at FINISH (no sample since)
    ModelCoding c = z.coding;
    c.deflate = false;
    o.bytes += serialized_size(dds::to_idl(z, c, 1, 1));
    c.deflate = true;
    o.bytes_deflated += serialized_size(dds::to_idl(z, c, 1, 1));
    ++o.models;
    o.cells += static_cast<int>(z.cells.size());
  }
  return o;
}

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr,
               "aquafel_model_bytes: %s\nusage: aquafel_model_bytes --map GRID.csv --truths TRUTHS.jsonl "
               "--vehicles V --profile reference|paper|improved [--encodings f32,f16,q8,q8-delta] [--threads N]\n",
               why.c_str());
  std::exit(2);
}
}  // namespace

int main(int argc, char** argv) {
  std::string map_path, truths_path, encodings = "f32,f16,q8,q8-delta";
  tools::ExperimentSpec spec;
  spec.planners = {Planner::kAquafelFederated};
  int threads = 2;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(a + " needs a value");
      return argv[++i];
    };
    if (a == "--map") map_path = value();
    else if (a == "--truths") truths_path = value();
    else if (a == "--vehicles") spec.vehicles = std::atoi(value().c_str());
    else if (a == "--profile") {
      if (!parse_profile(value(), &spec.profile)) usage("unknown profile");
    } else if (a == "--encodings") encodings = value();
    else if (a == "--threads") threads = std::max(1, std::atoi(value().c_str()));
    else usage("unknown option " + a);
  }
  if (map_path.empty() || truths_path.empty()) usage("--map and --truths are required");
  const LakeMap map = io::load_map(map_path, 100.0);
  spec.truths = io::load_truths_jsonl(truths_path);
  std::vector<const io::TruthRecord*> truths;
  for (const auto& t : spec.truths)
    if (t.vehicles == spec.vehicles) truths.push_back(&t);
  std::vector<ModelCoding> codings;
  std::stringstream ss(encodings);
  for (std::string s; std::getline(ss, s, ',');) {
    ModelCoding c;
    if (!parse_model_coding(s, &c)) usage("unknown encoding " + s);
    codings.push_back(c);
  }
  struct Job {
    std::size_t coding, truth;
  };
  std::vector<Job> jobs;
  for (std::size_t c = 0; c < codings.size(); ++c)
    for (std::size_t t = 0; t < truths.size(); ++t) jobs.push_back({c, t});
  std::vector<Outcome> out(jobs.size());
  std::atomic<std::size_t> next{0};
  auto worker = [&]() {
    for (std::size_t i; (i = next++) < jobs.size();) {
      const io::TruthRecord& t = *truths[jobs[i].truth];
      const GroundTruth truth = shekel_truth(map, t.peaks);
      MissionConfig m = tools::mission_for(spec, Planner::kAquafelFederated, t.seed, spec.exploration_km, map);
      m.model_coding = codings[jobs[i].coding];
      out[i] = run_one(map, truth, m);
    }
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();

  std::printf("# %d ASVs, profile %s, %zu ground truths\n", spec.vehicles, to_string(spec.profile), truths.size());
  std::printf("encoding seed mse_lake zone_models cells bytes bytes_deflated\n");
  for (std::size_t i = 0; i < jobs.size(); ++i)
    std::printf("%s %llu %.9g %d %d %ld %ld\n", to_string(codings[jobs[i].coding]).c_str(),
                static_cast<unsigned long long>(truths[jobs[i].truth]->seed), out[i].mse_lake, out[i].models,
                out[i].cells, out[i].bytes, out[i].bytes_deflated);
  std::printf("\n| encoding | mean lake MSE | vs f32 | bytes per zone model | deflated | ratio to f32 (raw / deflated) |\n");
  std::printf("|---|---|---|---|---|---|\n");
  double base_mse = 0, base_bytes = 0;
  for (std::size_t c = 0; c < codings.size(); ++c) {
    double mse = 0, bytes = 0, zbytes = 0, models = 0;
    for (std::size_t i = 0; i < jobs.size(); ++i)
      if (jobs[i].coding == c) {
        mse += out[i].mse_lake / double(truths.size());
        bytes += double(out[i].bytes);
        zbytes += double(out[i].bytes_deflated);
        models += out[i].models;
      }
    bytes /= std::max(1.0, models);
    zbytes /= std::max(1.0, models);
    if (c == 0) base_mse = mse, base_bytes = bytes;
    std::printf("| %s | %.6g | %+.2f %% | %.0f | %.0f | %.2f / %.2f |\n", to_string(codings[c]).c_str(), mse,
                100.0 * (mse / base_mse - 1.0), bytes, zbytes, base_bytes / bytes, base_bytes / zbytes);
  }
  return 0;
}
