#include "aquafel/io/formats.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "aquafel/core/truth.hpp"
#include "aquafel/io/scenario.hpp"

namespace aquafel::io {
namespace {

namespace fs = std::filesystem;

/// Runs `f`, expects a std::runtime_error and returns its message ("" if none was thrown).
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected std::runtime_error, got: " << e.what();
    return e.what();
  }
  ADD_FAILURE() << "expected std::runtime_error, nothing thrown";
  return "";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

class FormatsOnDisk : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           (std::string("aquafel_formats_") + info->test_suite_name() + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) const {
    const std::string p = (dir_ / name).string();
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  fs::path dir_;
};

// A truth from a JSONL file's line keeps that line's peaks (it is not generated from the
// line's seed), and the seed names it (the run's record and the truth figure's title).
TEST_F(FormatsOnDisk, ATruthFromAFileLineIsNamedByItsSeedAndNotGenerated) {
  const std::string truths = write("truths.jsonl",
                                   "{\"vehicles\": 4, \"seed\": 11, \"peaks\": [{\"x\": 1, \"y\": 2, \"c\": 3}]}\n"
                                   "{\"vehicles\": 4, \"seed\": 12, \"peaks\": [{\"x\": 5, \"y\": 6, \"c\": 7}]}\n");
  const Scenario s = parse_scenario(
      "name: t\nmap: pond.csv\nvehicles: 4\nplanner: aquafel_federated\ntruth: {file: " + truths + ", seed_line: 12}\n",
      (dir_ / "s.yaml").string());
  ASSERT_EQ(s.peaks.size(), 1u);
  EXPECT_EQ(s.peaks[0].x, 5);
  EXPECT_FALSE(s.truth_seed.has_value());
  ASSERT_TRUE(s.truth_file_seed.has_value());
  EXPECT_EQ(*s.truth_file_seed, 12u);
}

TEST(OccupancyCsv, ParsesRowsAsYAndColumnsAsX) {
  const LakeMap m = parse_occupancy_csv("0,1,1\r\n1,1,0\n\n0,0,1\n", "maps/lake.csv", 50.0);
  EXPECT_EQ(m.width(), 3);
  EXPECT_EQ(m.height(), 3);
  EXPECT_EQ(m.num_water(), 5);
  EXPECT_EQ(m.cell_size_m(), 50.0);
  EXPECT_EQ(m.name(), "lake");
  EXPECT_FALSE(m.is_water(Cell{0, 0}));
  EXPECT_TRUE(m.is_water(Cell{1, 0}));
  EXPECT_TRUE(m.is_water(Cell{0, 1}));
  EXPECT_FALSE(m.is_water(Cell{2, 1}));
  EXPECT_TRUE(m.is_water(Cell{2, 2}));
  EXPECT_EQ(m.water_cells()[0], (Cell{1, 0}));
  EXPECT_EQ(m.water_cells()[2], (Cell{0, 1}));
}

TEST(OccupancyCsv, NonNumberNamesTheLine) {
  const std::string e = error_of([] { parse_occupancy_csv("1,1\n1,1\n1,x\n", "bad.csv"); });
  EXPECT_TRUE(contains(e, "bad.csv:3:")) << e;
  EXPECT_TRUE(contains(e, "'x'")) << e;
  const std::string empty = error_of([] { parse_occupancy_csv("1,1\n1,,1\n", "bad.csv"); });
  EXPECT_TRUE(contains(empty, "bad.csv:2:")) << empty;
  const std::string junk = error_of([] { parse_occupancy_csv("1,1\n1,1abc\n", "bad.csv"); });
  EXPECT_TRUE(contains(junk, "bad.csv:2:")) << junk;
}

TEST(OccupancyCsv, RaggedRowNamesTheLine) {
  const std::string e = error_of([] { parse_occupancy_csv("1,1,1\n1,1,1\n1,1\n", "ragged.csv"); });
  EXPECT_TRUE(contains(e, "ragged.csv:3:")) << e;
}

TEST(OccupancyCsv, ValueOtherThanZeroOrOneNamesTheLine) {
  const std::string e = error_of([] { parse_occupancy_csv("1,1\n0,1\n1,2\n", "two.csv"); });
  EXPECT_TRUE(contains(e, "two.csv:3:")) << e;
  EXPECT_TRUE(contains(e, "column 2")) << e;
}

TEST(OccupancyCsv, ValueErrorAfterABlankLineNamesTheFileLine) {
  const std::string e = error_of([] { parse_occupancy_csv("1,1\n\n1,2\n", "two.csv"); });
  EXPECT_TRUE(contains(e, "two.csv:3:")) << e;
}

TEST(OccupancyCsv, EmptyOrDryGridIsAnError) {
  EXPECT_TRUE(contains(error_of([] { parse_occupancy_csv("\n\n", "empty.csv"); }), "empty.csv"));
  EXPECT_TRUE(contains(error_of([] { parse_occupancy_csv("0,0\n0,0\n", "dry.csv"); }), "dry.csv"));
}

TEST_F(FormatsOnDisk, LoadsOccupancyCsvAndMapByExtension) {
  const std::string p = write("pond.csv", "0,1\n1,1\n");
  const LakeMap a = load_occupancy_csv(p);
  EXPECT_EQ(a.num_water(), 3);
  EXPECT_EQ(a.name(), "pond");
  EXPECT_EQ(a.cell_size_m(), 100.0);
  const LakeMap b = load_map(p, 25.0);
  EXPECT_EQ(b.occupancy(), a.occupancy());
  EXPECT_EQ(b.cell_size_m(), 25.0);
}

TEST_F(FormatsOnDisk, LoadMapRejectsAnUnknownExtension) {
  const std::string p = write("pond.txt", "0,1\n1,1\n");
  const std::string e = error_of([&] { load_map(p); });
  EXPECT_TRUE(contains(e, "unknown map format")) << e;
  EXPECT_TRUE(contains(e, "pond.txt")) << e;
}

TEST(Files, MissingFileIsAnErrorNamingIt) {
  const std::string e = error_of([] { read_file("/nonexistent/aquafel/lake.csv"); });
  EXPECT_TRUE(contains(e, "/nonexistent/aquafel/lake.csv")) << e;
  EXPECT_THROW(load_map("/nonexistent/aquafel/lake.csv"), std::runtime_error);
}

TEST_F(FormatsOnDisk, TruthGridCsvMatchesTheMap) {
  const LakeMap m = parse_occupancy_csv("0,1,1\n1,1,0\n", "m.csv");
  const GroundTruth t = load_truth_grid_csv(write("t.csv", "0.1,0.2,0.3\n0.4,0.5,0.6\n"), m);
  EXPECT_EQ(t.at({2, 0}), 0.3);
  EXPECT_EQ(t.at({0, 1}), 0.4);
  EXPECT_EQ(t.on_water(m), (std::vector<double>{0.2, 0.3, 0.4, 0.5}));
  const std::string e = error_of([&] { load_truth_grid_csv(write("u.csv", "0.1,0.2\n0.4,0.5\n"), m); });
  EXPECT_TRUE(contains(e, "u.csv")) << e;
}

TEST(TruthsJsonl, GoodLinesParse) {
  const std::string text =
      R"({"vehicles": 4, "seed": 1000001, "peaks": [{"x": 88, "y": 127, "c": 178.5}, {"x": 27.5, "y": 86, "c": 448}], "water_min": 0.0125})"
      "\n\n"
      R"({"vehicles": 2, "seed": 7, "peaks": [{"x": 1, "y": 2, "c": 3}]})"
      "\n";
  const auto r = parse_truths_jsonl(text, "gt.jsonl");
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].vehicles, 4);
  EXPECT_EQ(r[0].seed, 1000001u);
  ASSERT_EQ(r[0].peaks.size(), 2u);
  EXPECT_EQ(r[0].peaks[0].x, 88.0);
  EXPECT_EQ(r[0].peaks[0].y, 127.0);
  EXPECT_EQ(r[0].peaks[0].c, 178.5);
  EXPECT_EQ(r[0].peaks[1].x, 27.5);
  EXPECT_EQ(r[0].water_min, 0.0125);
  EXPECT_EQ(r[0].line, 1);
  EXPECT_EQ(r[1].line, 3);
  EXPECT_EQ(r[1].water_min, -1.0);
}

TEST(TruthsJsonl, BadJsonNamesTheLine) {
  const std::string text = R"({"vehicles": 2, "seed": 1, "peaks": [{"x": 1, "y": 2, "c": 3}]})"
                           "\n"
                           R"({"vehicles": 2, "seed": 1, "peaks": [)"
                           "\n";
  const std::string e = error_of([&] { parse_truths_jsonl(text, "gt.jsonl"); });
  EXPECT_TRUE(contains(e, "gt.jsonl:2:")) << e;
}

TEST(TruthsJsonl, MissingPeaksNamesTheLine) {
  const std::string e =
      error_of([] { parse_truths_jsonl(R"({"vehicles": 2, "seed": 1})", "gt.jsonl"); });
  EXPECT_TRUE(contains(e, "gt.jsonl:1:")) << e;
  EXPECT_TRUE(contains(e, "peaks")) << e;
  const std::string empty = error_of(
      [] { parse_truths_jsonl("\n" R"({"vehicles": 2, "seed": 1, "peaks": []})", "gt.jsonl"); });
  EXPECT_TRUE(contains(empty, "gt.jsonl:2:")) << empty;
}

TEST(TruthsJsonl, NonNumericCNamesTheLineAndField) {
  const std::string text = R"({"vehicles": 2, "seed": 1, "peaks": [{"x": 1, "y": 2, "c": 3}]})"
                           "\n"
                           R"({"vehicles": 2, "seed": 1, "peaks": [{"x": 1, "y": 2, "c": "big"}]})"
                           "\n";
  const std::string e = error_of([&] { parse_truths_jsonl(text, "gt.jsonl"); });
  EXPECT_TRUE(contains(e, "gt.jsonl:2:")) << e;
  EXPECT_TRUE(contains(e, "\"c\"")) << e;
  const std::string neg = error_of([] {
    parse_truths_jsonl(R"({"vehicles": 2, "seed": 1, "peaks": [{"x": 1, "y": 2, "c": -3}]})",
                       "gt.jsonl");
  });
  EXPECT_TRUE(contains(neg, "gt.jsonl:1:")) << neg;
}

TEST(TruthsJsonl, OtherStructuralErrorsNameTheLine) {
  EXPECT_TRUE(contains(error_of([] { parse_truths_jsonl("[1, 2]", "gt.jsonl"); }), "gt.jsonl:1:"));
  EXPECT_TRUE(contains(
      error_of([] { parse_truths_jsonl(R"({"seed": 1, "peaks": [{"x": 1, "y": 2, "c": 3}]})", "gt.jsonl"); }),
      "vehicles"));
  EXPECT_TRUE(contains(error_of([] { parse_truths_jsonl("\n \n", "gt.jsonl"); }), "gt.jsonl"));
}

/// Fuzzing: nlohmann's get<int>() read 4294967300 as 4 (and get<uint64_t>() -1 as 2^64 - 1).
TEST(TruthsJsonl, IntegerOutOfRangeNamesTheLineAndKey) {
  const std::string peaks = R"("peaks": [{"x": 1, "y": 2, "c": 3}])";
  const std::string e = error_of([&] {
    parse_truths_jsonl("{\"vehicles\": 4294967300, \"seed\": 1, " + peaks + "}", "gt.jsonl");
  });
  EXPECT_TRUE(contains(e, "gt.jsonl:1: \"vehicles\" = 4294967300 is out of range (1..2147483647)"))
      << e;
  const std::string neg = error_of(
      [&] { parse_truths_jsonl("\n{\"vehicles\": 4, \"seed\": -1, " + peaks + "}", "gt.jsonl"); });
  EXPECT_TRUE(contains(neg, "gt.jsonl:2: \"seed\" = -1 is out of range")) << neg;
  const std::string zero = error_of(
      [&] { parse_truths_jsonl("{\"vehicles\": 0, \"seed\": 1, " + peaks + "}", "gt.jsonl"); });
  EXPECT_TRUE(contains(zero, "gt.jsonl:1: \"vehicles\" = 0 is out of range")) << zero;
  const auto big = parse_truths_jsonl(
      "{\"vehicles\": 2147483647, \"seed\": 18446744073709551615, " + peaks + "}", "gt.jsonl");
  EXPECT_EQ(big[0].vehicles, 2147483647);
  EXPECT_EQ(big[0].seed, 18446744073709551615u);
}

/// A valid scenario; `extra` lines are appended (later keys are added, not replaced).
std::string scenario_text(const std::string& replace_key = "", const std::string& with = "") {
  std::string t =
      "name: fuzz\n"
      "map: pond.csv\n"
      "cell_size_m: 100\n"
      "vehicles: 4\n"
      "planner: aquafel_federated\n"
      "distances_km: {exploration: 10, total: 20}\n"
      "truth:\n"
      "  peaks: [{x: 1, y: 2, c: 3}]\n"
      "seed: 1\n";
  if (!replace_key.empty()) {
    const auto at = t.find(replace_key + ":");
    const auto end = t.find('\n', at);
    t.replace(at, end - at, with);
  }
  return t;
}

TEST(Scenario, ValidTextParses) {
  const Scenario s = parse_scenario(scenario_text(), "dir/fuzz.yaml");
  EXPECT_EQ(s.mission.vehicles, 4);
  EXPECT_EQ(s.map_path, "dir/pond.csv");
  EXPECT_DOUBLE_EQ(s.mission.total_distance, 200.0);
}

TEST(Scenario, RadioBudgetTimersAreReadAndChecked) {
  const Scenario d = parse_scenario(scenario_text(), "s.yaml");
  EXPECT_DOUBLE_EQ(d.dds.announcement_s, 1.0);
  EXPECT_DOUBLE_EQ(d.protocol.heartbeat_s, ProtocolConfig{}.heartbeat_s);
  const Scenario s = parse_scenario(
      scenario_text() + "dds: {announcement_s: 30}\nprotocol: {heartbeat_s: 5, lease_s: 20}\n", "s.yaml");
  EXPECT_DOUBLE_EQ(s.dds.announcement_s, 30.0);
  EXPECT_DOUBLE_EQ(s.protocol.heartbeat_s, 5.0);
  EXPECT_DOUBLE_EQ(s.protocol.lease_s, 20.0);
  EXPECT_GE(s.protocol.join_lease_s, 20.0);  // never shorter than the lease
  const std::string lease =
      error_of([] { parse_scenario(scenario_text() + "protocol: {heartbeat_s: 5, lease_s: 8}\n", "s.yaml"); });
  EXPECT_TRUE(contains(lease, "lease_s must exceed two heartbeat periods")) << lease;
  EXPECT_DOUBLE_EQ(d.protocol.join_interval_s, 0.0);  // all at once
  const Scenario paced = parse_scenario(scenario_text() + "protocol: {join_interval_s: 10}\n", "s.yaml");
  EXPECT_DOUBLE_EQ(paced.protocol.due_s(3), 30.0);
  EXPECT_DOUBLE_EQ(parse_scenario(scenario_text() + "protocol: {join_lease_s: 120}\n", "s.yaml").protocol.join_lease_s, 120.0);
  const std::string short_lease = error_of(
      [] { parse_scenario(scenario_text() + "protocol: {heartbeat_s: 5, lease_s: 20, join_lease_s: 10}\n", "s.yaml"); });
  EXPECT_TRUE(contains(short_lease, "join_lease_s must be >= lease_s")) << short_lease;
  const std::string pace =
      error_of([] { parse_scenario(scenario_text() + "protocol: {join_interval_s: -1}\n", "s.yaml"); });
  EXPECT_TRUE(contains(pace, "join_interval_s must be in 0..600 s")) << pace;
  const Scenario radio = parse_scenario(scenario_text() + "protocol: {bye_s: 60, answer_s: 40}\n", "s.yaml");
  EXPECT_DOUBLE_EQ(radio.protocol.bye_s, 60.0);
  EXPECT_DOUBLE_EQ(radio.protocol.answer_s, 40.0);
  const std::string bye = error_of([] { parse_scenario(scenario_text() + "protocol: {bye_s: 0}\n", "s.yaml"); });
  EXPECT_TRUE(contains(bye, "bye_s must be a positive number of seconds")) << bye;
  const Scenario backoff = parse_scenario(scenario_text() + "protocol: {resend_s: 2, resend_max_s: 60}\n", "s.yaml");
  EXPECT_DOUBLE_EQ(backoff.protocol.resend_s, 2.0);
  EXPECT_DOUBLE_EQ(backoff.protocol.resend_max_s, 60.0);
  const std::string resend =
      error_of([] { parse_scenario(scenario_text() + "protocol: {resend_s: 10, resend_max_s: 5}\n", "s.yaml"); });
  EXPECT_TRUE(contains(resend, "resend_max_s must be >= resend_s")) << resend;
  const std::string ann = error_of([] { parse_scenario(scenario_text() + "dds: {announcement_s: 0}\n", "s.yaml"); });
  EXPECT_TRUE(contains(ann, "dds.announcement_s must be in 0.1..600 s")) << ann;
  EXPECT_EQ(d.dds.heartbeat_ms, 20);
  EXPECT_EQ(parse_scenario(scenario_text() + "dds: {heartbeat_ms: 5}\n", "s.yaml").dds.heartbeat_ms, 5);
  const std::string hb = error_of([] { parse_scenario(scenario_text() + "dds: {heartbeat_ms: 0}\n", "s.yaml"); });
  EXPECT_TRUE(contains(hb, "dds.heartbeat_ms must be in 1..3000 ms")) << hb;
  const std::string key = error_of([] { parse_scenario(scenario_text() + "protocol: {retry_s: 1}\n", "s.yaml"); });
  EXPECT_TRUE(contains(key, "retry_s")) << key;
}

TEST(Scenario, TopologyPlacesNodesAndRefusesContradictions) {
  const Scenario d = parse_scenario(scenario_text(), "s.yaml");  // lock-step: nodes at the start
  EXPECT_FALSE(d.nodes_at_plan);
  EXPECT_TRUE(parse_scenario(scenario_text() + "topology: {nodes: at-plan}\n", "s.yaml").nodes_at_plan);
  EXPECT_FALSE(parse_scenario(scenario_text() + "topology: {nodes: at-start}\n", "s.yaml").nodes_at_plan);
  EXPECT_FALSE(d.node_on_vehicle);
  const Scenario v = parse_scenario(scenario_text() + "topology: {placement: node-on-vehicle}\n", "s.yaml");
  EXPECT_TRUE(v.node_on_vehicle);
  EXPECT_TRUE(v.nodes_at_plan);  // the boat is known from the plan
  EXPECT_FALSE(parse_scenario(scenario_text() + "topology: {placement: node-per-zone}\n", "s.yaml").node_on_vehicle);
  const std::string bad =
      error_of([] { parse_scenario(scenario_text() + "topology: {placement: node-on-boat}\n", "s.yaml"); });
  EXPECT_TRUE(contains(bad, "topology.placement must be node-per-zone or node-on-vehicle, not 'node-on-boat'")) << bad;
  const std::string both = error_of(
      [] { parse_scenario(scenario_text() + "topology: {nodes: at-start, placement: node-on-vehicle}\n", "s.yaml"); });
  EXPECT_TRUE(contains(both, "node-on-vehicle needs nodes: at-plan")) << both;
}

TEST(Scenario, SensorPayloadBytesAreReadAndBounded) {
  EXPECT_EQ(parse_scenario(scenario_text(), "s.yaml").sample_payload_bytes, 0);
  EXPECT_EQ(parse_scenario(scenario_text() + "sensor: {payload_bytes: 1016}\n", "s.yaml").sample_payload_bytes, 1016);
  const std::string big = error_of([] { parse_scenario(scenario_text() + "sensor: {payload_bytes: 5000}\n", "s.yaml"); });
  EXPECT_TRUE(contains(big, "sensor.payload_bytes must be in 0..4096")) << big;
}

TEST(Scenario, SeveralWaterParametersEachWithItsTruth) {
  const std::string list =
      "parameters:\n"
      "  - {name: ph, field: pH, range: [6, 9], weight: 2, truth: {generate: {seed: 7}}}\n"
      "  - {name: oxygen, worse: low, range: [0, 12], truth: {peaks: [{x: 4, y: 5, c: 6}]}}\n";
  auto with_parameters = [](const std::string& params) {
    std::string t = scenario_text();
    t.replace(t.find("truth:"), std::string("truth:\n  peaks: [{x: 1, y: 2, c: 3}]\n").size(), params);
    return t;
  };
  const Scenario s = parse_scenario(with_parameters(list), "s.yaml");
  ASSERT_EQ(s.mission.gp.parameters.size(), 2u);
  EXPECT_EQ(s.mission.gp.parameters[0].name, "ph");
  EXPECT_DOUBLE_EQ(s.mission.gp.parameters[0].lo, 6.0);
  EXPECT_DOUBLE_EQ(s.mission.gp.parameters[0].hi, 9.0);
  EXPECT_DOUBLE_EQ(s.mission.gp.parameters[0].weight, 2.0);
  EXPECT_FALSE(s.mission.gp.parameters[0].low_is_worse);
  EXPECT_TRUE(s.mission.gp.parameters[1].low_is_worse);
  EXPECT_EQ(s.sensor_fields, (std::vector<std::string>{"pH", "oxygen"}));
  EXPECT_EQ(s.truth_seed.value_or(0), 7u);  // the first parameter's truth is the scenario's
  ASSERT_EQ(s.more_truths.size(), 1u);
  ASSERT_EQ(s.more_truths[0].peaks.size(), 1u);
  EXPECT_EQ(s.more_truths[0].peaks[0].c, 6.0);
  auto problems = [&](const std::string& params) {
    return error_of([&] { parse_scenario(with_parameters(params), "s.yaml"); });
  };
  const std::string both = error_of([&] { parse_scenario(scenario_text() + list, "s.yaml"); });
  EXPECT_TRUE(contains(both, "give the truth of each of 'parameters', not a top-level 'truth'")) << both;
  const std::string bad = problems(
      "parameters:\n"
      "  - {name: ph, range: [9, 6], truth: {generate: {seed: 7}}}\n"
      "  - {name: ph, worse: sideways, truth: {generate: {seed: 8}}}\n"
      "  - {field: x, truth: {generate: {seed: 9}}}\n"
      "  - {name: t, colour: red, truth: {generate: {seed: 9}}}\n"
      "  - {name: u}\n");
  EXPECT_TRUE(contains(bad, "parameters[0].range must be [lo, hi] with lo < hi")) << bad;
  EXPECT_TRUE(contains(bad, "parameters[1].worse must be high or low, not 'sideways'")) << bad;
  EXPECT_TRUE(contains(bad, "parameters[1]: name 'ph' is used twice")) << bad;
  EXPECT_TRUE(contains(bad, "parameters[2] needs a name")) << bad;
  EXPECT_TRUE(contains(bad, "colour")) << bad;
  EXPECT_TRUE(contains(bad, "parameters[4] needs a truth")) << bad;
  const std::string truth = problems("parameters:\n  - {name: ph, truth: {peaks: []}}\n");
  EXPECT_TRUE(contains(truth, "'parameters[0].truth.peaks' must be a non-empty list")) << truth;
}

TEST(Scenario, DriftingTruthIsReadAndBadDriftsNameTheProblem) {
  const Scenario s = parse_scenario(
      scenario_text("  peaks", "  generate: {seed: 7, drift: {speed_mps: 0.1, heading_deg: 45}}") +
          "clock: {mode: lockstep, speed_mps: 2}\n",
      "s.yaml");
  EXPECT_DOUBLE_EQ(s.truth_drift.speed_mps, 0.1);
  EXPECT_DOUBLE_EQ(s.truth_drift.heading_deg, 45.0);
  EXPECT_NEAR(truth_drift(s).x, 0.05 * std::sin(M_PI / 4), 1e-12);
  EXPECT_NEAR(truth_drift(s).y, -0.05 * std::cos(M_PI / 4), 1e-12);
  const Scenario p = parse_scenario(scenario_text("  peaks", "  peaks: [{x: 1, y: 2, c: 3}]\n  drift: {speed_mps: 0.2}"), "s.yaml");
  EXPECT_DOUBLE_EQ(p.truth_drift.speed_mps, 0.2);
  EXPECT_DOUBLE_EQ(parse_scenario(scenario_text(), "s.yaml").truth_drift.speed_mps, 0.0);
  const std::string neg = error_of([] {
    parse_scenario(scenario_text("  peaks", "  generate: {seed: 7, drift: {speed_mps: -1}}"), "s.yaml");
  });
  EXPECT_TRUE(contains(neg, "truth.generate.drift.speed_mps must be a number >= 0")) << neg;
  const std::string grid = error_of([] {
    parse_scenario(scenario_text("  peaks", "  grid: t.csv\n  drift: {speed_mps: 0.1}"), "s.yaml");
  });
  EXPECT_TRUE(contains(grid, "truth.drift needs a Shekel truth")) << grid;
  const std::string typo = error_of([] {
    parse_scenario(scenario_text("  peaks", "  generate: {seed: 7, drift: {speed: 0.1}}"), "s.yaml");
  });
  EXPECT_TRUE(contains(typo, "speed")) << typo;
}

TEST(Scenario, Ros2NamesAndNavSatFixAreRead) {
  const Scenario d = parse_scenario(scenario_text(), "s.yaml");
  EXPECT_FALSE(d.dds.ros2_names);
  EXPECT_FALSE(d.dds.navsatfix.has_value());  // then as ros2_names
  const Scenario r = parse_scenario(scenario_text() + "dds: {ros2_names: true}\n", "s.yaml");
  EXPECT_TRUE(r.dds.ros2_names);
  EXPECT_FALSE(r.dds.navsatfix.has_value());
  const Scenario n = parse_scenario(scenario_text() + "dds: {ros2_names: true, navsatfix: false}\n", "s.yaml");
  EXPECT_EQ(n.dds.navsatfix, std::optional<bool>(false));
  const std::string bad = error_of([] { parse_scenario(scenario_text() + "dds: {ros2_names: maybe}\n", "s.yaml"); });
  EXPECT_TRUE(contains(bad, "ros2_names")) << bad;
}

TEST(Scenario, FaultsParseAndBadOnesNameTheProblem) {
  const FaultSpec rate = parse_fault("{rate_kbps: 64}", 4, true);
  EXPECT_EQ(rate.kind, FaultSpec::Kind::kRate);
  EXPECT_DOUBLE_EQ(rate.rate_kbps, 64.0);
  EXPECT_TRUE(rate.needs_isolation());
  EXPECT_EQ(parse_fault("{at: 0.4, kill: vehicle/2}", 4, true).kind, FaultSpec::Kind::kKill);
  EXPECT_TRUE(contains(error_of([] { parse_fault("{rate_kbps: 2}", 4, true); }), "rate_kbps must be in [8, 1000000]"));
  EXPECT_TRUE(contains(error_of([] { parse_fault("{rate_kbps: 64, loss: 0.1}", 4, true); }), "exactly one of"));
  EXPECT_TRUE(contains(error_of([] { parse_fault("{at: 0.4, kill: node/1}", 4, false); }), "no zone nodes"));
}

TEST(Scenario, IntegerOutOfRangeNamesTheFileLineAndKey) {
  const std::string v =
      error_of([] { parse_scenario(scenario_text("vehicles", "vehicles: 4294967300"), "s.yaml"); });
  EXPECT_TRUE(contains(v, "s.yaml:4: 'vehicles' = 4294967300 is out of range")) << v;
  const std::string neg =
      error_of([] { parse_scenario(scenario_text("seed", "seed: -1"), "s.yaml"); });
  EXPECT_TRUE(contains(neg, "s.yaml:9: 'seed' = -1 is out of range")) << neg;
  const std::string huge = error_of(
      [] { parse_scenario(scenario_text("seed", "seed: 18446744073709551616"), "s.yaml"); });
  EXPECT_TRUE(contains(huge, "s.yaml:9: 'seed' = 18446744073709551616 is out of range")) << huge;
  const std::string dds =
      error_of([] { parse_scenario(scenario_text() + "dds: {domain: 4294967307}\n", "s.yaml"); });
  EXPECT_TRUE(contains(dds, "s.yaml:10: 'dds.domain' = 4294967307 is out of range")) << dds;
}

TEST(Scenario, DuplicateKeysAreRefusedNamingBothLines) {
  const std::string top =
      error_of([] { parse_scenario(scenario_text() + "vehicles: 8\n", "s.yaml"); });
  EXPECT_TRUE(contains(top, "s.yaml:10: duplicate key 'vehicles' (first at line 4)")) << top;
  const std::string nested = error_of([] {
    parse_scenario(scenario_text("distances_km", "distances_km: {total: 20, total: 5}"), "s.yaml");
  });
  EXPECT_TRUE(contains(nested, "s.yaml:6: duplicate key 'distances_km.total'")) << nested;
  const std::string in_list = error_of([] {
    parse_scenario(scenario_text("  peaks", "  peaks: [{x: 1, y: 2, c: 3, x: 9}]"), "s.yaml");
  });
  EXPECT_TRUE(contains(in_list, "s.yaml:8: duplicate key 'truth.peaks[0].x'")) << in_list;
}

TEST(Scenario, KeyWithoutAValueIsRefused) {
  for (const char* v : {"cell_size_m: null", "cell_size_m:", "cell_size_m: ~"}) {
    const std::string e =
        error_of([&] { parse_scenario(scenario_text("cell_size_m", v), "s.yaml"); });
    EXPECT_TRUE(contains(e, "s.yaml:3: 'cell_size_m' has no value")) << v << ": " << e;
  }
  const std::string total = error_of([] {
    parse_scenario(scenario_text("distances_km", "distances_km: {exploration: 10, total: }"),
                   "s.yaml");
  });
  EXPECT_TRUE(contains(total, "s.yaml:6: 'distances_km.total' has no value")) << total;
  const std::string peaks =
      error_of([] { parse_scenario(scenario_text("  peaks", "  peaks: []"), "s.yaml"); });
  EXPECT_TRUE(contains(peaks, "s.yaml:8: 'truth.peaks' must be a non-empty list")) << peaks;
  const std::string scalar =
      error_of([] { parse_scenario(scenario_text("  peaks", "  peaks: [1]"), "s.yaml"); });
  EXPECT_TRUE(contains(scalar, "s.yaml:8: each peak needs")) << scalar;
}

TEST(Scenario, DistancesMustBeFiniteAndBounded) {
  for (const char* total : {"1e308", "4294967296", "1001", ".inf", ".nan", "0", "-5"}) {
    const std::string e = error_of([&] {
      parse_scenario(scenario_text("distances_km", std::string("distances_km: {exploration: 10, "
                                                               "total: ") +
                                                       total + "}"),
                     "s.yaml");
    });
    EXPECT_TRUE(contains(e, "s.yaml:6: 'distances_km.total' must be")) << total << ": " << e;
  }
  const std::string expl = error_of([] {
    parse_scenario(scenario_text("distances_km", "distances_km: {exploration: 30, total: 20}"),
                   "s.yaml");
  });
  EXPECT_TRUE(contains(expl,
                       "s.yaml:6: 'distances_km.exploration' must be > 0 and < "
                       "distances_km.total, not 30"))
      << expl;
  const Scenario longest = parse_scenario(
      scenario_text("distances_km", "distances_km: {exploration: 10, total: 1000}"), "s.yaml");
  EXPECT_DOUBLE_EQ(longest.mission.total_distance, 1e4);
  const std::string lambda =
      error_of([] { parse_scenario(scenario_text() + "mission: {lambda: .inf}\n", "s.yaml"); });
  EXPECT_TRUE(contains(lambda, "s.yaml:10: 'mission.lambda' must be a finite number")) << lambda;
}

TEST_F(FormatsOnDisk, ShippedScenariosFitTheDenseGp) {
  int n = 0;
  for (const auto& f : fs::directory_iterator(std::string(AQUAFEL_SOURCE_DIR) + "/scenarios")) {
    if (f.path().extension() != ".yaml") continue;
    const Scenario s = load_scenario(f.path().string());
    const LakeMap map = scenario_map(s);
    EXPECT_NO_THROW(scenario_mission(s, map)) << f.path();
    ++n;
  }
  EXPECT_GT(n, 0);
}

/// Fuzzing: a 1000 x 1000 all-water grid ran for minutes with GBs of memory.
TEST_F(FormatsOnDisk, LakeBeyondTheDenseGpIsRefusedNamingTheFiles) {
  std::string row;
  for (int x = 0; x < 1000; ++x) row += x ? ",1" : "1";
  std::string grid;
  for (int y = 0; y < 1000; ++y) grid += row + "\n";
  const std::string csv = write("pond.csv", grid);
  const std::string yaml = write("big.yaml", scenario_text());
  const Scenario s = load_scenario(yaml);
  const LakeMap map = scenario_map(s);
  const std::string e = error_of([&] { scenario_mission(s, map); });
  EXPECT_TRUE(contains(e, yaml + ": map " + csv + ": the lake has 1000000 water cells")) << e;
  EXPECT_TRUE(contains(e, "gmrf")) << e;
}

/// The reference directory: $AQUAFEL_REFERENCE_DIR, else <source>/../shared/reference.
std::string reference_dir() {
  if (const char* d = std::getenv("AQUAFEL_REFERENCE_DIR")) return d;
  return std::string(AQUAFEL_SOURCE_DIR) + "/../shared/reference";
}

TEST(ReferenceTruths, ShekelWaterMinimumReproducesEveryGroundTruth) {
  const std::string grid = reference_dir() + "/ypacarai_grid_100x150.csv";
  const std::string truths = reference_dir() + "/ground_truths.jsonl";
  if (!fs::exists(grid) || !fs::exists(truths))
    GTEST_SKIP() << "reference files not found in " << reference_dir();
  const LakeMap map = load_occupancy_csv(grid);
  EXPECT_EQ(map.width(), 100);
  EXPECT_EQ(map.height(), 150);
  const auto records = load_truths_jsonl(truths);
  ASSERT_FALSE(records.empty());
  int checked = 0;
  for (const auto& r : records) {
    if (r.water_min < 0) continue;
    const GroundTruth t = shekel_truth(map, r.peaks);
    EXPECT_NEAR(t.water_min(map), r.water_min, 1e-9)
        << "line " << r.line << " (V " << r.vehicles << ", seed " << r.seed << ")";
    // A peak lies on water: the water maximum is 1.
    double mx = 0.0;
    for (double v : t.on_water(map)) mx = std::max(mx, v);
    EXPECT_NEAR(mx, 1.0, 1e-12) << "line " << r.line;
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(records.size()));
}

}  // namespace
}  // namespace aquafel::io
