// System tests: whole scenarios through the aquafel-run runner (separate processes over DDS on
// loopback, or in network namespaces the runner creates and removes). Each test uses its own DDS
// domain. Every run is bounded by the runner's --timeout.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {
namespace fs = std::filesystem;

const std::string kBin = AQUAFEL_BINARY_DIR;
const std::string kSrc = AQUAFEL_SOURCE_DIR;

struct Outcome {
  int exit_code = -1;
  std::string output;
  nlohmann::json report;
};

std::string temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("aquafel-system-" + name + "-" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

Outcome run(const std::string& cmd, const std::string& out_dir = "") {
  Outcome o;
  const std::string log = out_dir.empty() ? temp_dir("cmd") + "/output.txt" : out_dir + "/output.txt";
  const int rc = std::system((cmd + " > " + log + " 2>&1").c_str());
  o.exit_code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  std::ifstream f(log);
  std::stringstream s;
  s << f.rdbuf();
  o.output = s.str();
  if (!out_dir.empty() && fs::exists(out_dir + "/report.json")) {
    std::ifstream r(out_dir + "/report.json");
    o.report = nlohmann::json::parse(r);
  }
  return o;
}

Outcome run_scenario(const std::string& scenario, const std::string& tag, int domain,
                     const std::string& extra = "", int timeout_s = 90) {
  const std::string dir = temp_dir(tag);
  return run(kBin + "/tools/aquafel-run " + kSrc + "/scenarios/" + scenario + " --out " + dir +
                 " --no-figures --timeout " + std::to_string(timeout_s) + " --domain " + std::to_string(domain) +
                 " " + extra,
             dir);
}

void expect_same_mission(const nlohmann::json& a, const nlohmann::json& b) {
  ASSERT_TRUE(a.contains("metrics")) << a.dump();
  ASSERT_TRUE(b.contains("metrics")) << b.dump();
  EXPECT_EQ(a["samples"], b["samples"]);
  EXPECT_EQ(a["fits"], b["fits"]);
  // Identical samples and models give bit-identical metrics.
  EXPECT_EQ(a["metrics"]["mse_lake"].get<double>(), b["metrics"]["mse_lake"].get<double>());
  EXPECT_EQ(a["metrics"]["peak_error_per_zone"], b["metrics"]["peak_error_per_zone"]);
  EXPECT_EQ(a["metrics"]["mse_zones_per_zone"], b["metrics"]["mse_zones_per_zone"]);
}

void expect_all_processes_ok(const nlohmann::json& report, int expected) {
  ASSERT_TRUE(report.contains("processes"));
  EXPECT_EQ(static_cast<int>(report["processes"].size()), expected);
  for (const auto& p : report["processes"]) EXPECT_EQ(p["exit_code"].get<int>(), 0) << p.dump();
}

TEST(DistributedRun, FederatedMatchesInProcessRun) {
  const Outcome d = run_scenario("ypacarai-4asv-federated.yaml", "fed", 151);
  ASSERT_EQ(d.exit_code, 0) << d.output;
  expect_all_processes_ok(d.report, 1 + 4 + 4);
  const Outcome p = run_scenario("ypacarai-4asv-federated.yaml", "fed-ip", 151, "--in-process");
  ASSERT_EQ(p.exit_code, 0) << p.output;
  expect_same_mission(d.report, p.report);
  EXPECT_LT(d.report["wall_s"].get<double>(), 60.0);  // a hang guard; speed is in docs/benchmarks.md
  // Zone models crossed the server's link; every topic counted.
  EXPECT_GT(d.report["traffic"]["topics"]["aquafel/model"]["bytes"].get<long>(), 0);
  EXPECT_GT(d.report["traffic"]["server_link"]["in_bytes"].get<long>(), 0);
}

TEST(DistributedRun, CentralizedMatchesInProcessRun) {
  const Outcome d = run_scenario("ypacarai-4asv-centralized.yaml", "cen", 152);
  ASSERT_EQ(d.exit_code, 0) << d.output;
  expect_all_processes_ok(d.report, 1 + 4);
  const Outcome p = run_scenario("ypacarai-4asv-centralized.yaml", "cen-ip", 152, "--in-process");
  ASSERT_EQ(p.exit_code, 0) << p.output;
  expect_same_mission(d.report, p.report);
  EXPECT_LT(d.report["wall_s"].get<double>(), 60.0);  // a hang guard; speed is in docs/benchmarks.md
  EXPECT_FALSE(d.report["traffic"]["topics"].contains("aquafel/model"));
}

TEST(DistributedRun, IsolatedHostsReportWireBytesAndNothingLeaves) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root for network namespaces";
  const Outcome d = run_scenario("ypacarai-4asv-federated.yaml", "iso", 153, "--isolate");
  ASSERT_EQ(d.exit_code, 0) << d.output;
  expect_all_processes_ok(d.report, 9);
  const auto& ifs = d.report["traffic"]["interfaces"];
  ASSERT_EQ(ifs.size(), 9u);
  for (const auto& [host, c] : ifs.items()) {
    EXPECT_GT(c["tx_bytes"].get<long>(), 0) << host;
    EXPECT_GT(c["rx_bytes"].get<long>(), 0) << host;
  }
  // The bridge's nftables counter of packets addressed outside the test subnet.
  EXPECT_EQ(d.report["traffic"]["leaked_packets"].get<long>(), 0);
  // The namespaces are gone.
  const Outcome ns = run("ip netns list");
  EXPECT_EQ(ns.output.find("aqf" + std::to_string(getpid())), std::string::npos) << ns.output;
  const Outcome p = run_scenario("ypacarai-4asv-federated.yaml", "iso-ip", 153, "--in-process");
  expect_same_mission(d.report, p.report);
}

TEST(Containers, ComposeFileIsValidAndNamesTheThreeServices) {
  const Outcome o = run("docker-compose -f " + kSrc + "/docker/compose.yaml config --services");
  if (o.exit_code == 127) GTEST_SKIP() << "docker-compose is not installed";
  ASSERT_EQ(o.exit_code, 0) << o.output;
  for (const char* service : {"server", "node", "vehicle"})
    EXPECT_NE(o.output.find(service), std::string::npos) << service << " missing:\n" << o.output;
}

TEST(Containers, ContainerTopologyRunsInNamespacesWithTheContainerProfile) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root for network namespaces";
  const Outcome d = run_scenario("ypacarai-4asv-federated.yaml", "ctr", 155,
                                 "--isolate --dds-profile " + kSrc + "/docker/dds-containers.xml");
  ASSERT_EQ(d.exit_code, 0) << d.output;
  expect_all_processes_ok(d.report, 9);
  EXPECT_EQ(d.report["traffic"]["leaked_packets"].get<long>(), 0);
  const Outcome p = run_scenario("ypacarai-4asv-federated.yaml", "ctr-ip", 155, "--in-process");
  expect_same_mission(d.report, p.report);
}

TEST(DistributedRun, RealTimeScenarioCompletesUnderAMinute) {
  const Outcome d = run_scenario("ypacarai-4asv-realtime.yaml", "rt", 154);
  ASSERT_EQ(d.exit_code, 0) << d.output;
  expect_all_processes_ok(d.report, 9);
  EXPECT_LT(d.report["wall_s"].get<double>(), 60.0);
  // Asynchronous, so not identical to lock-step, but a useful map.
  EXPECT_LT(d.report["metrics"]["mse_lake"].get<double>(), 0.01);
  EXPECT_GT(d.report["samples"].get<int>(), 100);
}

struct ThresholdCase {
  const char* scenario;
  int domain;
  double max_mse_lake;
};

class ScenarioSet : public ::testing::TestWithParam<ThresholdCase> {};

TEST_P(ScenarioSet, LockStepScenarioMeetsItsMetricThreshold) {
  const auto& c = GetParam();
  const Outcome d = run_scenario(c.scenario, std::string("set-") + std::to_string(c.domain), c.domain);
  ASSERT_EQ(d.exit_code, 0) << d.output;
  EXPECT_LT(d.report["metrics"]["mse_lake"].get<double>(), c.max_mse_lake) << c.scenario;
  EXPECT_EQ(d.report["rejected_samples"].get<int>(), 0);
}

INSTANTIATE_TEST_SUITE_P(
    Scenarios, ScenarioSet,
    ::testing::Values(ThresholdCase{"ypacarai-2asv-federated.yaml", 161, 0.05},
                      ThresholdCase{"ypacarai-6asv-federated.yaml", 162, 0.01},
                      ThresholdCase{"ypacarai-8asv-federated.yaml", 163, 0.01},
                      ThresholdCase{"ypacarai-8asv-centralized.yaml", 164, 0.01}),
    [](const ::testing::TestParamInfo<ThresholdCase>& info) {
      std::string n = info.param.scenario;
      n = n.substr(0, n.find('.'));
      for (char& ch : n)
        if (ch == '-') ch = '_';
      return n;
    });

// Scripted faults (scenarios/faults): the mission completes, no sample taken is lost, every
// lost peer is detected within 5 s, nothing is left running, and the map stays good.
struct FaultCase {
  const char* scenario;
  int domain;
  bool isolate;
  double max_mse_lake;
  bool detected;  ///< the fault must be detected (a peer declared lost)
  long min_taken = 50;
};

class FaultScenarios : public ::testing::TestWithParam<FaultCase> {};

TEST_P(FaultScenarios, MissionCompletesWithNoSampleLost) {
  const FaultCase& c = GetParam();
  if (c.isolate && geteuid() != 0) GTEST_SKIP() << "needs root for network namespaces (nftables loss)";
  // The partition missions take about 90 s (60 s clean + 30 s holding): a wide bound.
  const Outcome d = run_scenario(std::string("faults/") + c.scenario + ".yaml", c.scenario, c.domain,
                                 c.isolate ? "--isolate" : "", 240);
  ASSERT_EQ(d.exit_code, 0) << d.output;
  const auto& r = d.report;
  ASSERT_TRUE(r.contains("delivery")) << r.dump();
  EXPECT_EQ(r["delivery"]["lost"].get<long>(), 0) << r["delivery"].dump();
  EXPECT_GE(r["delivery"]["taken"].get<long>(), c.min_taken);
  EXPECT_TRUE(r["orphans"].empty()) << r["orphans"].dump();
  EXPECT_LE(r["metrics"]["mse_lake"].get<double>(), c.max_mse_lake);
  ASSERT_FALSE(r["faults"].empty());
  for (const auto& f : r["faults"]) {
    ASSERT_FALSE(f["at_s"].is_null()) << f.dump();
    if (c.detected) {
      ASSERT_FALSE(f["detected_after_s"].is_null()) << f.dump();
      EXPECT_LE(f["detected_after_s"].get<double>(), 5.0) << f.dump();
    }
    // Issue 8 B.7: guidance resumes within 5 s of a partition's heal (the vehicles' failsafe
    // records; the partitions are long enough for the partitioned side to hold).
    if (f.contains("healed_at_s")) {
      ASSERT_GE(f["vehicles_holding_at_heal"].get<int>(), 1) << f.dump();
      ASSERT_FALSE(f["guidance_resumed_after_heal_s"].is_null()) << "a holding vehicle never resumed: " << f.dump();
      EXPECT_LE(f["guidance_resumed_after_heal_s"].get<double>(), 5.0) << f.dump();
    }
  }
}

// Thresholds: the clean lock-step run gives MSE lake 0.000545 (restarts and loss must give the
// same map, bit for bit); losing a vehicle or a zone node for good costs part of a zone. The
// partition scenarios (3 + 3 km at 50x) give 0.0172 clean (aquafel-run --no-faults): 1.5x that.
// A real-time mission that loses a vehicle for good varies run to run (0.0024-0.0083 measured
// in five runs) with where the lost vehicle's zone lies.
INSTANTIATE_TEST_SUITE_P(
    Faults, FaultScenarios,
    ::testing::Values(FaultCase{"lockstep-vehicle-lost", 160, false, 0.004, true},
                      FaultCase{"lockstep-vehicle-restart", 161, false, 0.002, false},
                      FaultCase{"lockstep-node-lost", 162, false, 0.004, true},
                      FaultCase{"lockstep-node-restart", 163, false, 0.000546, false},
                      FaultCase{"lockstep-server-restart", 164, false, 0.000546, false},
                      FaultCase{"lockstep-loss", 165, true, 0.000546, false},
                      FaultCase{"realtime-loss", 166, true, 0.003, false},
                      FaultCase{"realtime-vehicle-lost", 167, false, 0.012, true},
                      // 0.00049-0.00073 in six runs after the take-over fix.
                      FaultCase{"realtime-node-lost", 168, false, 0.003, true},
                      // Restarts in real time: 0.00056 (vehicle) and 0.00073 (server) measured.
                      FaultCase{"realtime-vehicle-restart", 171, false, 0.003, false},
                      FaultCase{"realtime-server-restart", 172, false, 0.003, false},
                      FaultCase{"realtime-partition-vehicle", 169, true, 0.026, false, 20},
                      FaultCase{"realtime-partition-server", 170, true, 0.026, false, 20}),
    [](const ::testing::TestParamInfo<FaultCase>& i) {
      std::string n = i.param.scenario;
      for (char& ch : n)
        if (ch == '-') ch = '_';
      return n;
    });

TEST(BadInput, MalformedScenarioNamesTheLineAndKey) {
  const std::string dir = temp_dir("bad");
  std::ofstream(dir + "/bad.yaml") << "name: x\nmap: " << kSrc
                                   << "/scenarios/maps/ypacarai.geojson\nvehicles: 4\nplaner: lawnmower\n"
                                      "truth: {generate: {seed: 1}}\n";
  const Outcome o = run(kBin + "/tools/aquafel-run " + dir + "/bad.yaml --out " + dir + "/out");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.output.find("bad.yaml:4"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("unknown key 'planer'"), std::string::npos) << o.output;
}

TEST(BadInput, UnknownPlannerIsAClearError) {
  const std::string dir = temp_dir("planner");
  std::ofstream(dir + "/p.yaml") << "map: " << kSrc << "/scenarios/maps/ypacarai.geojson\nvehicles: 4\n"
                                 << "planner: spiral\ntruth: {generate: {seed: 1}}\n";
  const Outcome o = run(kBin + "/tools/aquafel-run " + dir + "/p.yaml --out " + dir + "/out");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.output.find("unknown planner 'spiral'"), std::string::npos) << o.output;
}

TEST(BadInput, VehicleIdOutsideTheFleetIsRefused) {
  const Outcome o = run(kBin + "/vehicle/aquafel-vehicle --scenario " + kSrc +
                        "/scenarios/ypacarai-4asv-federated.yaml --id 7 --domain 165 --timeout 2");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.output.find("vehicle id 7 is outside the fleet of 4"), std::string::npos) << o.output;
}

TEST(BadInput, EveryExecutableExplainsItsOptions) {
  for (const std::string exe : {"/server/aquafel-server", "/node/aquafel-node", "/vehicle/aquafel-vehicle",
                                "/tools/aquafel-run", "/tools/aquafel-experiment"}) {
    const Outcome o = run(kBin + exe + " --help");
    EXPECT_EQ(o.exit_code, 0) << exe;
    EXPECT_NE(o.output.find("Usage"), std::string::npos) << exe << o.output;
  }
}

}  // namespace
