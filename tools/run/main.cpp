/// aquafel-run: runs a scenario and gathers its results (metrics, figures, report.json).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "aquafel/io/scenario.hpp"
#include "experiment/report.hpp"

namespace {
using namespace aquafel;
const char* kHelp = R"(aquafel-run - run one monitoring scenario and gather its results

Usage:
  aquafel-run SCENARIO.yaml --out DIR [options]

  SCENARIO.yaml    scenario file (see scenarios/README.md), e.g.
                   scenarios/ypacarai-4asv-federated.yaml
  --out DIR        results folder (created): report.json, figures/*.png
  --in-process     run the server, zone-node and vehicle roles in this process (lock-step)
  --no-figures     skip the PNG figures
  -h, --help       this text

Exit status: 0 when the mission finished, 1 on an error (message on stderr), 2 on bad usage.
)";
}  // namespace

int main(int argc, char** argv) {
  std::string scenario_path, out;
  bool figures = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      std::fputs(kHelp, stdout);
      return 0;
    } else if (a == "--out" && i + 1 < argc) out = argv[++i];
    else if (a == "--in-process") {
    } else if (a == "--no-figures") figures = false;
    else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "aquafel-run: unknown option '%s' (see --help)\n", a.c_str());
      return 2;
    } else if (scenario_path.empty()) scenario_path = a;
    else {
      std::fprintf(stderr, "aquafel-run: more than one scenario given (see --help)\n");
      return 2;
    }
  }
  if (scenario_path.empty() || out.empty()) {
    std::fprintf(stderr, "aquafel-run: need SCENARIO and --out DIR (see --help)\n");
    return 2;
  }
  try {
    const io::Scenario sc = io::load_scenario(scenario_path);
    const LakeMap map = io::scenario_map(sc);
    const GroundTruth truth = io::scenario_truth(sc, map);
    const MissionConfig mission = io::scenario_mission(sc, map);
    std::filesystem::create_directories(out);
    const auto t0 = std::chrono::steady_clock::now();
    tools::RunRecord rec;
    rec.planner = mission.planner;
    rec.seed = mission.seed;
    rec.run_seed = mission.seed;
    rec.result = simulate(map, truth, mission);
    rec.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rec.metrics = score(map, truth, mission, rec.result);
    auto mean = [](const std::vector<double>& v) {
      double s = 0;
      for (double x : v) s += x;
      return v.empty() ? 0.0 : s / double(v.size());
    };
    nlohmann::json j;
    j["scenario"] = sc.name;
    j["mode"] = "in-process";
    j["planner"] = to_string(mission.planner);
    j["profile"] = to_string(mission.profile);
    j["vehicles"] = mission.vehicles;
    j["metrics"] = {{"mse_lake", rec.metrics.mse_lake},
                    {"peak_error", mean(rec.metrics.peak_error)},
                    {"mse_zones", mean(rec.metrics.mse_zones)},
                    {"peak_error_per_zone", rec.metrics.peak_error},
                    {"mse_zones_per_zone", rec.metrics.mse_zones}};
    j["samples"] = rec.result.samples;
    j["fits"] = rec.result.fits;
    j["processes"] = nlohmann::json::array();
    j["traffic"] = nlohmann::json::object();
    j["wall_s"] = rec.wall_s;
    tools::write_text(out + "/report.json", j.dump(2) + "\n");
    if (figures) {
      std::filesystem::create_directories(out + "/figures");
      tools::write_run_figures(out + "/figures", "", map, truth, rec, true);
    }
    std::printf("scenario %s (%s, profile %s, %d vehicles, map %s: %d water cells)\n", sc.name.c_str(),
                to_string(mission.planner), to_string(mission.profile), mission.vehicles,
                map.name().c_str(), map.num_water());
    std::printf("| metric | value |\n|---|---|\n| MSE lake | %.6f |\n| peak error (mean over GT zones) | %.6f |\n"
                "| MSE action zones (mean) | %.6f |\n| samples | %d |\n| wall time [s] | %.3f |\n",
                rec.metrics.mse_lake, mean(rec.metrics.peak_error), mean(rec.metrics.mse_zones),
                rec.result.samples, rec.wall_s);
    std::printf("results in %s\n", out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "aquafel-run: %s\n", e.what());
    return 1;
  }
  return 0;
}
