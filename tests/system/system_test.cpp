// System tests: whole scenarios through the aquafel-run runner (separate processes over DDS on
// loopback, or in network namespaces the runner creates and removes). Each test uses its own DDS
// domain. Every run is bounded by the runner's --timeout.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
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

/// This process's run folders (logs, reports, each run's fleet PKI with its CA keys): removed
/// when every test of the process passed, kept for a look when one failed.
std::set<std::string>& run_dirs() {
  static std::set<std::string> dirs;
  return dirs;
}

class RemoveRunDirsIfAllPassed : public ::testing::Environment {
 public:
  void TearDown() override {
    if (!::testing::UnitTest::GetInstance()->Passed()) return;
    for (const auto& d : run_dirs()) fs::remove_all(d);
  }
};
[[maybe_unused]] const auto* const kRunDirCleanup = ::testing::AddGlobalTestEnvironment(new RemoveRunDirsIfAllPassed);

std::string temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("aquafel-system-" + name + "-" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  run_dirs().insert(d.string());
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

/// The scenario distributed (every process exiting 0; processes = 0 skips that check) and
/// in-process: the same mission, bit for bit. The distributed run's outcome, for more checks.
struct Twins {
  Outcome distributed, in_process;
};
Twins run_twins(const std::string& scenario, const std::string& tag, int domain, int processes) {
  Twins t;
  t.distributed = run_scenario(scenario, tag, domain);
  EXPECT_EQ(t.distributed.exit_code, 0) << t.distributed.output;
  if (processes > 0) expect_all_processes_ok(t.distributed.report, processes);
  t.in_process = run_scenario(scenario, tag + "-ip", domain, "--in-process");
  EXPECT_EQ(t.in_process.exit_code, 0) << t.in_process.output;
  expect_same_mission(t.distributed.report, t.in_process.report);
  return t;
}

TEST(DistributedRun, FederatedMatchesInProcessRun) {
  const Outcome d = run_twins("ypacarai-4asv-federated.yaml", "fed", 151, 1 + 4 + 4).distributed;
  ASSERT_EQ(d.exit_code, 0);
  EXPECT_LT(d.report["wall_s"].get<double>(), 60.0);  // a hang guard; speed is in docs/benchmarks.md
  // Zone models crossed the server's link; every topic counted.
  EXPECT_GT(d.report["traffic"]["topics"]["aquafel/model"]["bytes"].get<long>(), 0);
  EXPECT_GT(d.report["traffic"]["server_link"]["in_bytes"].get<long>(), 0);
}

// A spare vehicle (fewer zones than vehicles, spare_vehicles_explore): it follows the server's
// fleet guidance after the switch and its samples go to the central model, over DDS as in-process.
TEST(DistributedRun, SpareVehicleExploresUnderTheServerAsInProcess) {
  const Outcome d = run_twins("../tests/system/data/ypacarai-2asv-spare.yaml", "spare", 189, 0).distributed;
  ASSERT_EQ(d.exit_code, 0);
  EXPECT_EQ(d.report["delivery"]["lost"].get<long>(), 0);
  const fs::path dir = fs::temp_directory_path() / ("aquafel-system-spare-" + std::to_string(getpid()));
  std::ifstream f(dir / "result.json");
  const auto result = nlohmann::json::parse(f);
  EXPECT_EQ(result["plan"]["assignment"], nlohmann::json::parse("[0, -1]"));
}

TEST(DistributedRun, CompactZoneModelsMatchInProcessRun) {
  // A non-default model encoding (q8; the default p8-delta+deflate runs in the test above): the
  // zone nodes quantise in the core, so DDS delivers what the in-memory bus does.
  const Outcome d = run_twins("../tests/system/data/ypacarai-4asv-federated-q8.yaml", "fed-q8", 156, 0).distributed;
  ASSERT_EQ(d.exit_code, 0);
  EXPECT_GT(d.report["traffic"]["topics"]["aquafel/model"]["bytes"].get<long>(), 0);
}

TEST(DistributedRun, CentralizedMatchesInProcessRun) {
  const Outcome d = run_twins("ypacarai-4asv-centralized.yaml", "cen", 152, 1 + 4).distributed;
  ASSERT_EQ(d.exit_code, 0);
  EXPECT_LT(d.report["wall_s"].get<double>(), 60.0);  // a hang guard; speed is in docs/benchmarks.md
  EXPECT_FALSE(d.report["traffic"]["topics"].contains("aquafel/model"));
}

// A folder used before holds that run's journals and sample stores: a second run into it starts
// clean (it once appended to the stores, and would have resumed the old journals).
TEST(DistributedRun, ASecondRunIntoTheSameFolderStartsClean) {
  const std::string dir = temp_dir("again");
  const std::string cmd = kBin + "/tools/aquafel-run " + kSrc + "/scenarios/ypacarai-4asv-centralized.yaml --out " + dir +
                          " --no-figures --timeout 90 --domain 175";
  const Outcome first = run(cmd, dir);
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const Outcome second = run(cmd, dir);
  ASSERT_EQ(second.exit_code, 0) << second.output;
  for (const char* k : {"taken", "accepted", "lost", "held"})  // duplicates depend on timing
    EXPECT_EQ(second.report["delivery"][k], first.report["delivery"][k]) << k << ": " << second.report["delivery"].dump();
  EXPECT_EQ(second.report["delivery"]["lost"].get<long>(), 0);
  expect_same_mission(first.report, second.report);
}

// Moving pollution: the drifting truth, the samples' mission clock and each learner's drift
// estimate cross DDS (Sample.clock, ModelGrid.drift_x/drift_y/clock): the distributed lock-step
// mission is the in-process one, bit for bit, drift estimates included.
TEST(DistributedRun, DriftingTruthMissionMatchesInProcessRunAndEstimatesTheCurrent) {
  const Twins t = run_twins("ypacarai-4asv-drift.yaml", "drift", 174, 1 + 4 + 4);
  const nlohmann::json& d = t.distributed.report;
  ASSERT_TRUE(d.contains("drift")) << d.dump();
  EXPECT_EQ(d["drift"], t.in_process.report["drift"]);
  EXPECT_DOUBLE_EQ(d["drift"]["truth"]["speed_mps"].get<double>(), 0.1);
  EXPECT_FALSE(d["drift"]["zones"].empty());  // one estimate per action zone
  // The map is scored where the field is at the end: 0.0033 here; the static twin (no
  // model.drift) scores 0.0374 there (docs/benchmarks.md).
  EXPECT_LT(d["metrics"]["mse_lake"].get<double>(), 0.006);
}

// The same in real time: the samples' clock is the mission time, not the odometry; nothing is
// lost, and the map at the end is far closer to the moved field than a static one (0.042).
TEST(DistributedRun, DriftingTruthInRealTimeIsMappedWhereItIsAtTheEnd) {
  const Outcome d = run_scenario("../tests/system/data/ypacarai-4asv-drift-realtime.yaml", "drift-rt", 176, "", 120);
  ASSERT_EQ(d.exit_code, 0) << d.output;
  ASSERT_TRUE(d.report.contains("drift")) << d.report.dump();
  EXPECT_EQ(d.report["delivery"]["lost"].get<long>(), 0) << d.report["delivery"].dump();
  EXPECT_GT(d.report["drift"]["end_clock"].get<double>(), 199.0);  // 20 km at 100 m cells, and the holds
  EXPECT_LT(d.report["metrics"]["mse_lake"].get<double>(), 0.01);
  EXPECT_LT(d.report["drift"]["lake_error_mps"].get<double>(), 0.05)  // of a 0.1 m/s current
      << d.report["drift"].dump();
}

// Several water parameters: every sample's K values and every zone model's K grids cross DDS
// (Sample.more, ModelGrid.extra); the distributed lock-step mission is the in-process one, bit
// for bit, in every parameter, and each parameter is mapped (lake MSE 0.00013-0.00041 measured).
TEST(DistributedRun, SeveralWaterParametersMatchInProcessRunAndEachIsMapped) {
  const Twins t = run_twins("ypacarai-4asv-multiparam.yaml", "multi", 178, 1 + 4 + 4);
  const nlohmann::json& d = t.distributed.report;
  ASSERT_TRUE(d.contains("per_parameter")) << d.dump();
  EXPECT_EQ(d["per_parameter"], t.in_process.report["per_parameter"]);
  ASSERT_EQ(d["per_parameter"].size(), 3u);
  for (const auto& p : d["per_parameter"]) {
    EXPECT_LT(p["mse_lake"].get<double>(), 0.001) << p.dump();
    EXPECT_LT(p["peak_error"].get<double>(), 0.01) << p.dump();
  }
  EXPECT_EQ(d["metrics"]["mse_lake"], d["per_parameter"][0]["mse_lake"]);  // the first parameter's
  EXPECT_EQ(d["delivery"]["lost"].get<long>(), 0);
  // One GeoTIFF pair per parameter (maps/NAME/), each on the grid and georeference of maps/.
  const fs::path dir = fs::temp_directory_path() / ("aquafel-system-multi-" + std::to_string(getpid()));
  auto info = [](const fs::path& tif) {
    std::string text;
    if (FILE* p = popen(("gdalinfo -json " + tif.string() + " 2>/dev/null").c_str(), "r")) {
      char buf[4096];
      for (std::size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) text.append(buf, n);
      pclose(p);
    }
    return nlohmann::json::parse(text, nullptr, false);
  };
  const nlohmann::json first = info(dir / "maps" / "mean.tif");
  ASSERT_TRUE(first.is_object() && first.contains("size")) << "gdalinfo could not read " << (dir / "maps" / "mean.tif");
  for (const auto& p : d["per_parameter"])
    for (const char* layer : {"mean.tif", "std.tif"}) {
      const nlohmann::json j = info(dir / "maps" / p["name"].get<std::string>() / layer);
      ASSERT_TRUE(j.is_object() && j.contains("size")) << p["name"] << " " << layer;
      EXPECT_EQ(j["size"], first["size"]);
      EXPECT_EQ(j["geoTransform"], first["geoTransform"]);
      EXPECT_EQ(j["coordinateSystem"]["wkt"], first["coordinateSystem"]["wkt"]);
      EXPECT_EQ(j["bands"][0]["type"], "Float32");
      EXPECT_TRUE(j["bands"][0].contains("noDataValue")) << layer;
    }
}

// The same in real time with a zone node SIGKILLed at 60 %: nothing lost, the server maps the
// node's zone in every parameter from the resent samples.
TEST(DistributedRun, SeveralWaterParametersInRealTimeSurviveALostZoneNode) {
  const Outcome d = run_scenario("../tests/system/data/ypacarai-4asv-multiparam-realtime.yaml", "multi-rt", 179, "", 150);
  ASSERT_EQ(d.exit_code, 0) << d.output;
  EXPECT_EQ(d.report["delivery"]["lost"].get<long>(), 0) << d.report["delivery"].dump();
  bool taken_over = false;
  for (const auto& e : d.report["events"]) taken_over |= e["what"] == "zone taken over by the server";
  EXPECT_TRUE(taken_over) << d.report["events"].dump();
  ASSERT_EQ(d.report["per_parameter"].size(), 3u) << d.report.dump();
  for (const auto& p : d.report["per_parameter"]) EXPECT_LT(p["mse_lake"].get<double>(), 0.005) << p.dump();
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

// Issue 10.3: each zone node on one of its zone's boats. Node K shares the first assigned
// vehicle's host (network namespace); the hosts of nodes report nothing, as nothing runs there,
// and the lock-step mission is the node-per-zone one, bit for bit.
TEST(DistributedRun, NodeOnVehicleSharesItsBoatsHostAndGivesTheSameMission) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root for network namespaces";
  const Outcome d = run_scenario("ypacarai-4asv-node-on-vehicle.yaml", "nov", 157, "--isolate");
  ASSERT_EQ(d.exit_code, 0) << d.output;
  expect_all_processes_ok(d.report, 9);
  const auto& ifs = d.report["traffic"]["interfaces"];
  ASSERT_EQ(ifs.size(), 5u) << ifs.dump();  // the server and four boats
  int boats_with_a_node = 0;
  for (const auto& [host, c] : ifs.items()) {
    const std::string role = c["role"].get<std::string>();
    EXPECT_NE(role.rfind("node/", 0), 0u) << host << " runs a node on its own host: " << role;
    boats_with_a_node += role.find("+node/") != std::string::npos;
    EXPECT_GT(c["tx_bytes"].get<long>(), 0) << host;
  }
  int nodes_started = 0;
  for (const auto& pr : d.report["processes"]) nodes_started += pr["role"] == "node" && pr["started"].get<bool>();
  EXPECT_GT(nodes_started, 0);
  EXPECT_EQ(boats_with_a_node, nodes_started) << ifs.dump();  // one zone per vehicle here
  EXPECT_EQ(d.report["traffic"]["leaked_packets"].get<long>(), 0);
  const Outcome p = run_scenario("ypacarai-4asv-federated.yaml", "nov-ip", 157, "--in-process");
  ASSERT_EQ(p.exit_code, 0) << p.output;
  expect_same_mission(d.report, p.report);
}

TEST(Containers, ComposeFileIsValidAndGivesEachServiceOnlyItsOwnIdentity) {
  const Outcome o = run("docker-compose -f " + kSrc + "/docker/compose.yaml config");
  if (o.exit_code == 127) GTEST_SKIP() << "docker-compose is not installed";
  ASSERT_EQ(o.exit_code, 0) << o.output;
  // server, node-0..3, vehicle-0..3: each mounts only its own identity's export as its PKI,
  // and a node's or vehicle's command gives that id (an id claimed at run time would need
  // every identity in every container).
  std::vector<std::pair<std::string, int>> services = {{"server", -1}};
  for (int k = 0; k < 4; ++k) services.emplace_back("node-" + std::to_string(k), k);
  for (int k = 0; k < 4; ++k) services.emplace_back("vehicle-" + std::to_string(k), k);
  // A top-level entry of the config output: from "\n  name:\n" to the next line indented by two.
  auto block = [&o](const std::string& name) {
    const auto at = o.output.find("\n  " + name + ":\n");
    if (at == std::string::npos) return std::string();
    const std::regex next("\n  [a-z]");
    std::smatch m;
    const auto from = o.output.cbegin() + static_cast<std::ptrdiff_t>(at + 1);
    return std::regex_search(from + 1, o.output.cend(), m, next) ? std::string(from, m[0].first + 1) : std::string(from, o.output.cend());
  };
  for (const auto& [tag, id] : services) {
    const std::string service = block(tag);
    ASSERT_FALSE(service.empty()) << tag << " missing:\n" << o.output;
    std::string secret = "pki_" + tag;
    std::replace(secret.begin(), secret.end(), '-', '_');
    EXPECT_NE(service.find("- source: " + secret + "\n      target: aquafel_pki"), std::string::npos)
        << tag << ":\n" << service;
    EXPECT_TRUE(std::regex_search(block(secret), std::regex("\n    file: \\S+/export/" + tag + "\n")))
        << tag << ": its secret is not its own export";
    if (id >= 0) EXPECT_NE(service.find("- --id\n    - '" + std::to_string(id) + "'"), std::string::npos) << service;
  }
  EXPECT_EQ(o.output.find("- auto"), std::string::npos) << "an id claimed at run time";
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

// The sparse backend end to end, in one process (no DDS): the report names the model, its size
// and refresh times, and the run's peak memory.
TEST(GmrfScenario, InProcessRunReportsTheModel) {
  const Outcome p = run_scenario("ypacarai-4asv-gmrf.yaml", "gmrf-ip", 100, "--in-process", 300);
  ASSERT_EQ(p.exit_code, 0) << p.output;
  const auto& m = p.report["model"];
  EXPECT_EQ(m["backend"], "gmrf");
  EXPECT_GT(m["cells"].get<int>(), 5000);
  // The cell lattice at 100 m and the default 10-cell lattice extension beyond the shore.
  EXPECT_GT(m["nodes"].get<int>(), m["cells"].get<int>());
  EXPECT_LT(m["nodes"].get<int>(), 3 * m["cells"].get<int>());
  EXPECT_GT(m["samples"].get<int>(), 20);
  EXPECT_GT(m["refreshes"].get<int>(), 10);
  EXPECT_GT(m["refresh_s_max"].get<double>(), 0.0);
  EXPECT_LE(m["refresh_s_median"].get<double>(), m["refresh_s_max"].get<double>());
  EXPECT_GT(p.report["peak_rss"]["max_mb"].get<double>(), 1.0);
  EXPECT_LT(p.report["metrics"]["mse_lake"].get<double>(), 0.01);
}

struct ThresholdCase {
  const char* scenario;
  int domain;
  double max_mse_lake;
};

class ScenarioSet : public ::testing::TestWithParam<ThresholdCase> {};

TEST_P(ScenarioSet, LockStepScenarioMeetsItsMetricThreshold) {
  const auto& c = GetParam();
  // A long bound: a secured start-up of 17 processes took up to 35 s on a loaded machine.
  const Outcome d = run_scenario(c.scenario, std::string("set-") + std::to_string(c.domain), c.domain, "", 160);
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
  EXPECT_LE(r["metrics"]["mse_lake"].get<double>(), c.max_mse_lake) << "events: " << r["events"].dump();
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
                      // 20 % loss in real time, profile reference: 0.00054 median (0.00098 max)
                      // over 10 seeds, but like any reference mission it now and then leaves a
                      // true peak without a zone: 0.0060 (CI, 3 zones) and 0.0035 (CI
                      // 2026-12-22: 4 zones from 72 exploration samples, one true peak missed,
                      // its peak error 0.23), nothing lost in either. Loss itself is checked
                      // by delivery.lost; this bound only says the map held together. Its
                      // nodes start with the mission (the scenario says why): with them at the
                      // plan, 0.0028-0.0076 in 5 runs and once 0.0113 (2026-12-24).
                      FaultCase{"realtime-loss", 166, true, 0.008, false},
                      FaultCase{"realtime-vehicle-lost", 167, false, 0.012, true},
                      // 0.00049-0.00073 in six runs after the take-over fix.
                      FaultCase{"realtime-node-lost", 168, false, 0.003, true},
                      // Restarts in real time: 0.00056 (vehicle) and 0.00073 (server) measured.
                      FaultCase{"realtime-vehicle-restart", 171, false, 0.003, false},
                      FaultCase{"realtime-server-restart", 172, false, 0.003, false},
                      // At the switch: 2 of about 20 runs gave 0.0049 until the switch waited for
                      // the samples in flight (c2a0daf); 22 of 22 gave 0.00043-0.00077 since ed075cc.
                      FaultCase{"realtime-server-restart-at-switch", 173, false, 0.003, false},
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

// ---- DDS Security (issue 9): domains 86-99 ---------------------------------------------------

namespace sec {

std::string make_pki(const std::string& tag, int vehicles, int nodes) {
  const std::string dir = temp_dir("pki-" + tag);
  const Outcome o = run(kBin + "/tools/aquafel-pki init " + dir + " --force --vehicles " + std::to_string(vehicles) +
                        " --nodes " + std::to_string(nodes));
  EXPECT_EQ(o.exit_code, 0) << o.output;
  return dir;
}

/// The scenario with `dds_keys` ("key: value, ") added to its dds mapping, as a file in a temp dir.
std::string scenario_copy(const std::string& scenario, const std::string& dds_keys, const std::string& tag) {
  std::ifstream in(kSrc + "/scenarios/" + scenario);
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  const auto m = text.find("map: maps/");
  text.replace(m, 10, "map: " + kSrc + "/scenarios/maps/");
  const auto d = text.find("dds: {");
  text.replace(d, 6, "dds: {" + dds_keys);
  const std::string path = temp_dir(tag) + "/" + scenario;
  std::ofstream(path) << text;
  return path;
}

/// The scenario with dds.security off (the explicit, insecure opt-out), as a file in a temp dir.
std::string insecure_copy(const std::string& scenario) { return scenario_copy(scenario, "security: off, ", "insecure"); }

Outcome run_file(const std::string& scenario_path, const std::string& tag, int domain, const std::string& extra = "",
                 int timeout_s = 90) {
  const std::string dir = temp_dir(tag);
  return run(kBin + "/tools/aquafel-run " + scenario_path + " --out " + dir + " --no-figures --timeout " +
                 std::to_string(timeout_s) + " --domain " + std::to_string(domain) + " " + extra,
             dir);
}

pid_t spawn(const std::string& cmd) {
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", ("exec " + cmd).c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

/// Waits (bounded) for the process; SIGKILLs it at the bound. Its exit code, or -1 if killed.
int reap(pid_t pid, int seconds) {
  for (int i = 0; i < seconds * 10; ++i) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    usleep(100000);
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  return -1;
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream f(path);
  if (!f) return nlohmann::json();
  return nlohmann::json::parse(f, nullptr, false);
}

/// An attacker on the mission's domain for the whole run (aquafel-intruder), forging vehicle
/// `as_vehicle`'s samples with `value`.
struct Intruder {
  pid_t pid = -1;
  std::string out;
  Intruder(const std::string& tag, int domain, const std::string& stop_file, const std::string& pki_args,
           int as_vehicle = 0, double value = 1000.0) {
    out = temp_dir("intruder-" + tag) + "/heard.json";
    pid = spawn(kBin + "/tests/system/aquafel-intruder --scenario " + kSrc + "/scenarios/ypacarai-2asv-federated.yaml" +
                " --domain " + std::to_string(domain) + " --seconds 80 --until-file " + stop_file + " --as-vehicle " +
                std::to_string(as_vehicle) + " --value " + std::to_string(value) + " --out " + out + " " + pki_args +
                " > " + out + ".log 2>&1");
  }
  nlohmann::json heard() {
    reap(pid, 20);
    return read_json(out);
  }
};

void expect_fleet_samples_only(const nlohmann::json& report) {
  ASSERT_TRUE(report.contains("delivery")) << report.dump();
  // Every accepted sample is one the fleet's own vehicles took: none of the forged ones.
  EXPECT_EQ(report["delivery"]["accepted"].get<long>() + report["delivery"]["rejected"].get<long>(),
            report["delivery"]["taken"].get<long>())
      << report["delivery"].dump();
  EXPECT_EQ(report["delivery"]["lost"].get<long>(), 0);
}

}  // namespace sec

TEST(Security, DefaultRunIsSecuredAndEqualsItsUnsecuredTwin) {
  const Outcome d = run_scenario("ypacarai-4asv-federated.yaml", "sec-default", 86);
  ASSERT_EQ(d.exit_code, 0) << d.output;
  EXPECT_TRUE(d.report["security"]["enabled"].get<bool>());
  EXPECT_NE(d.report["security"]["pki"].get<std::string>().find("/pki"), std::string::npos);  // OUT/pki
  EXPECT_TRUE(d.report["rejections"].empty()) << d.report["rejections"].dump();
  const Outcome u = sec::run_file(sec::insecure_copy("ypacarai-4asv-federated.yaml"), "sec-default-off", 86);
  ASSERT_EQ(u.exit_code, 0) << u.output;
  EXPECT_FALSE(u.report["security"]["enabled"].get<bool>());
  expect_same_mission(d.report, u.report);
}

TEST(Security, NoCertificatesOrAnotherFleetsPkiNeverMatch) {
  // (a) a participant without certificates and (b) one with a valid-looking identity from another
  // aquafel-pki init join the domain during the whole mission, forging vehicle 0's samples.
  const std::string fleet = sec::make_pki("ab-fleet", 2, 2), other = sec::make_pki("ab-other", 2, 2);
  const std::string dir = temp_dir("sec-ab");
  sec::Intruder plain("plain", 87, dir + "/report.json", "");
  sec::Intruder stranger("stranger", 87, dir + "/report.json", "--pki " + other + " --identity vehicle/0");
  const Outcome d = run(kBin + "/tools/aquafel-run " + kSrc + "/scenarios/ypacarai-2asv-federated.yaml --out " + dir +
                            " --no-figures --timeout 90 --domain 87 --pki " + fleet,
                        dir);
  ASSERT_EQ(d.exit_code, 0) << d.output;
  for (auto* who : {&plain, &stranger}) {
    const auto h = who->heard();
    ASSERT_TRUE(h.is_object()) << who->out;
    EXPECT_GT(h["written"].get<long>(), 0) << h.dump();  // it did try
    EXPECT_EQ(h["matched_readers"].get<long>(), 0) << h.dump();
    for (const auto& [topic, n] : h["received"].items()) EXPECT_EQ(n.get<long>(), 0) << topic << " " << h.dump();
  }
  sec::expect_fleet_samples_only(d.report);
  EXPECT_TRUE(d.report["rejections"].empty()) << d.report["rejections"].dump();  // nothing got that far
  const Outcome p = run_scenario("ypacarai-2asv-federated.yaml", "sec-ab-ip", 87, "--in-process");
  expect_same_mission(d.report, p.report);
}

TEST(Security, AVehicleIdentityCannotSpeakForAnotherVehicle) {
  // (c) a valid vehicle-2 identity of the fleet (a boat not in this 2-vehicle mission) publishes
  // plausible samples, states and hellos as vehicle 0. The mission is three times the 2-ASV
  // default (60 km, about 4 s): the 1.4 s one once ended, under a loaded ctest -j2, before the
  // liar's secured handshake with the server completed.
  const std::string fleet = sec::make_pki("c-fleet", 3, 2);
  std::string scenario = sec::scenario_copy("ypacarai-2asv-federated.yaml", "", "sec-c-scenario");
  {
    std::ifstream in(scenario);
    std::stringstream text;
    text << in.rdbuf();
    std::string t = text.str();
    const auto at = t.find("distances_km:");
    ASSERT_NE(at, std::string::npos);
    t.replace(at, t.find('\n', at) - at, "distances_km: {exploration: 30, total: 60}");
    std::ofstream(scenario) << t;
  }
  const std::string dir = temp_dir("sec-c");
  sec::Intruder liar("liar", 88, dir + "/report.json", "--pki " + fleet + " --identity vehicle/2", 0, 0.5);
  const Outcome d = run(kBin + "/tools/aquafel-run " + scenario + " --out " + dir +
                            " --no-figures --timeout 90 --domain 88 --pki " + fleet,
                        dir);
  ASSERT_EQ(d.exit_code, 0) << d.output;
  const auto h = liar.heard();
  ASSERT_TRUE(h.is_object());
  EXPECT_GT(h["matched_readers"].get<long>(), 0) << h.dump();  // it is a member of the fleet
  EXPECT_GT(h["received"]["command"].get<long>(), 0) << h.dump();  // and may read
  sec::expect_fleet_samples_only(d.report);
  ASSERT_TRUE(d.report["rejections"].contains("identity_mismatch")) << d.report.dump();
  EXPECT_GT(d.report["rejections"]["identity_mismatch"].get<long>(), 10);
  const Outcome p = sec::run_file(scenario, "sec-c-ip", 88, "--in-process");
  expect_same_mission(d.report, p.report);
}

TEST(Security, ARogueServerCannotCommandTheFleet) {
  // (d) two rogue servers start before the real one: one without certificates (the insecure
  // opt-out), one with a valid vehicle identity instead of the server's.
  const std::string fleet = sec::make_pki("d-fleet", 2, 2);
  const std::string insecure = sec::insecure_copy("ypacarai-2asv-federated.yaml");
  const std::string r1 = temp_dir("rogue1"), r2 = temp_dir("rogue2");
  const pid_t rogue1 = sec::spawn(kBin + "/server/aquafel-server --scenario " + insecure +
                                  " --domain 89 --timeout 20 --out " + r1 + " > " + r1 + "/log.txt 2>&1");
  const pid_t rogue2 = sec::spawn(kBin + "/server/aquafel-server --scenario " + kSrc +
                                  "/scenarios/ypacarai-2asv-federated.yaml --domain 89 --timeout 20 --pki " + fleet +
                                  " --identity vehicle/1 --out " + r2 + " > " + r2 + "/log.txt 2>&1");
  usleep(300000);
  const std::string dir = temp_dir("sec-d");
  const Outcome d = run(kBin + "/tools/aquafel-run " + kSrc + "/scenarios/ypacarai-2asv-federated.yaml --out " + dir +
                            " --no-figures --timeout 90 --domain 89 --pki " + fleet,
                        dir);
  EXPECT_NE(sec::reap(rogue2, 30), 0);  // access control refused its command writer
  sec::reap(rogue1, 1);
  ASSERT_EQ(d.exit_code, 0) << d.output;
  EXPECT_FALSE(fs::exists(r1 + "/result.json"));
  EXPECT_FALSE(fs::exists(r2 + "/result.json"));
  sec::expect_fleet_samples_only(d.report);
  const Outcome p = run_scenario("ypacarai-2asv-federated.yaml", "sec-d-ip", 89, "--in-process");
  expect_same_mission(d.report, p.report);
}

namespace sec {

struct WireScan {
  /// "aquafel/" outside a permissions document. The DDS Security handshake carries each
  /// participant's signed permissions (which topics it may publish: <topic>aquafel/...</topic>)
  /// in clear, by the specification; discovery (SEDP, with the endpoints' topic names) and data
  /// must not show any.
  bool topic_names = false;
  int in_permissions = 0;    ///< occurrences inside the handshake's permissions documents
  int values = 0;            ///< sample values (their 8-byte doubles) found
  int checked = 0;
  long bytes = 0;
};

WireScan scan_capture(const std::string& pcap, const std::string& out_dir) {
  WireScan w;
  std::ifstream f(pcap, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  const std::string wire = s.str();
  w.bytes = static_cast<long>(wire.size());
  for (auto at = wire.find("aquafel/"); at != std::string::npos; at = wire.find("aquafel/", at + 1)) {
    // In the permissions documents of the handshakes: <topic>aquafel/..., <topic>rt/aquafel/...
    const bool granted = (at >= 7 && wire.compare(at - 7, 7, "<topic>") == 0) ||
                         (at >= 10 && wire.compare(at - 10, 10, "<topic>rt/") == 0);
    if (granted) ++w.in_permissions;
    else w.topic_names = true;
  }
  for (const auto& e : fs::directory_iterator(out_dir + "/roles")) {
    if (e.path().filename().string().rfind("vehicle-", 0) != 0) continue;
    std::ifstream csv(e.path() / "samples.csv");
    std::string line;
    std::getline(csv, line);  // header
    while (std::getline(csv, line) && w.checked < 200) {
      std::stringstream l(line);
      std::string field;
      for (int i = 0; i < 9 && std::getline(l, field, ','); ++i) {
      }
      const double v = std::stod(field);
      char raw[8];
      std::memcpy(raw, &v, 8);
      ++w.checked;
      if (wire.find(std::string(raw, 8)) != std::string::npos) ++w.values;
    }
  }
  return w;
}

}  // namespace sec

TEST(Security, NothingReadableOnTheWire) {
  // (e) every frame on the test's bridge is captured; a secured run shows no topic name and no
  // sample value, the unsecured twin both (so the scan finds them when they are there).
  if (geteuid() != 0) GTEST_SKIP() << "needs root for network namespaces";
  if (!fs::exists("/usr/bin/tcpdump")) GTEST_SKIP() << "tcpdump is not installed";
  const std::string dir = temp_dir("sec-wire"), pcap = dir + "/wire.pcap";
  const Outcome d = run(kBin + "/tools/aquafel-run " + kSrc + "/scenarios/ypacarai-2asv-federated.yaml --out " + dir +
                            " --no-figures --timeout 90 --domain 90 --isolate --capture " + pcap,
                        dir);
  ASSERT_EQ(d.exit_code, 0) << d.output;
  const sec::WireScan w = sec::scan_capture(pcap, dir);
  EXPECT_GT(w.bytes, 100000);
  EXPECT_GT(w.checked, 20);
  EXPECT_FALSE(w.topic_names);
  EXPECT_GT(w.in_permissions, 0);  // the handshakes were captured
  EXPECT_EQ(w.values, 0) << "of " << w.checked;
  EXPECT_EQ(d.report["traffic"]["leaked_packets"].get<long>(), 0);

  const std::string udir = temp_dir("sec-wire-off"), upcap = udir + "/wire.pcap";
  const Outcome u = run(kBin + "/tools/aquafel-run " + sec::insecure_copy("ypacarai-2asv-federated.yaml") + " --out " +
                            udir + " --no-figures --timeout 90 --domain 90 --isolate --capture " + upcap,
                        udir);
  ASSERT_EQ(u.exit_code, 0) << u.output;
  const sec::WireScan uw = sec::scan_capture(upcap, udir);
  EXPECT_TRUE(uw.topic_names);
  EXPECT_GT(uw.values, uw.checked / 2) << "of " << uw.checked;
  expect_same_mission(d.report, u.report);
}

TEST(Security, ContainerTopologyAndRealTimeRunSecuredAsUnsecured) {
  // (f) the container topology (namespaces, the containers' DDS profile) and the real-time
  // scenario, secured (the default) and with the opt-out.
  if (geteuid() == 0) {
    const std::string profile = " --isolate --dds-profile " + kSrc + "/docker/dds-containers.xml";
    const Outcome d = run_scenario("ypacarai-4asv-federated.yaml", "sec-ctr", 91, profile);
    ASSERT_EQ(d.exit_code, 0) << d.output;
    EXPECT_TRUE(d.report["security"]["enabled"].get<bool>());
    const Outcome u = sec::run_file(sec::insecure_copy("ypacarai-4asv-federated.yaml"), "sec-ctr-off", 91, profile);
    ASSERT_EQ(u.exit_code, 0) << u.output;
    expect_same_mission(d.report, u.report);
  }
  const Outcome r = run_scenario("ypacarai-4asv-realtime.yaml", "sec-rt", 92);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(r.report["security"]["enabled"].get<bool>());
  EXPECT_TRUE(r.report["rejections"].empty()) << r.report["rejections"].dump();
  const Outcome ru = sec::run_file(sec::insecure_copy("ypacarai-4asv-realtime.yaml"), "sec-rt-off", 92);
  ASSERT_EQ(ru.exit_code, 0) << ru.output;
  // Asynchronous: not bit-identical run to run, secured or not (how many samples a vehicle takes
  // depends on the timing: 183 to 226 in two runs on a loaded machine); both map the lake as well.
  for (const Outcome* o : {&r, &ru}) {
    EXPECT_LT(o->report["metrics"]["mse_lake"].get<double>(), 0.01);
    EXPECT_GT(o->report["samples"].get<int>(), 100);
    sec::expect_fleet_samples_only(o->report);
  }
}

// ---- ROS 2 naming (issue 13 item 4): domain 203 ---------------------------------------------

TEST(Ros2Names, SecuredLockStepMissionUnderRos2NamesEqualsTheInProcessRun) {
  // dds: {ros2_names: true}: topics rt/aquafel/..., ROS 2 type names, and (its default with
  // ROS 2 names) every vehicle's NavSatFix; the same samples and bit-identical metrics.
  const Outcome d = sec::run_file(sec::scenario_copy("ypacarai-2asv-federated.yaml", "ros2_names: true, ", "ros2-scenario"),
                                  "ros2", 203);
  ASSERT_EQ(d.exit_code, 0) << d.output;
  EXPECT_TRUE(d.report["security"]["enabled"].get<bool>());
  expect_all_processes_ok(d.report, 1 + 2 + 2);
  const Outcome p = run_scenario("ypacarai-2asv-federated.yaml", "ros2-ip", 203, "--in-process");
  ASSERT_EQ(p.exit_code, 0) << p.output;
  expect_same_mission(d.report, p.report);
  const auto& topics = d.report["traffic"]["topics"];
  EXPECT_TRUE(topics.contains("rt/aquafel/sample")) << topics.dump();
  EXPECT_FALSE(topics.contains("aquafel/sample")) << topics.dump();
  for (const char* fix : {"rt/aquafel/vehicle_0/fix", "rt/aquafel/vehicle_1/fix"}) {
    ASSERT_TRUE(topics.contains(fix)) << topics.dump();
    EXPECT_GT(topics[fix]["bytes"].get<long>(), 0);
  }
}
