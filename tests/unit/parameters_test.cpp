// Several water parameters per sample: the contamination index, one model per parameter in every
// learner, zone models with one grid per parameter, per-parameter metrics, and the multi-parameter
// mission on the in-memory bus (clean, under loss, and with a zone node lost).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "aquafel/core/bus.hpp"
#include "aquafel/core/learner.hpp"
#include "aquafel/core/metrics.hpp"
#include "aquafel/core/server.hpp"
#include "aquafel/core/server_role.hpp"
#include "aquafel/core/simulator.hpp"
#include "aquafel/core/vehicle_role.hpp"
#include "aquafel/core/zone_node.hpp"
#include "test_maps.hpp"

namespace aquafel {
namespace {

std::vector<WaterParameter> two_parameters() {
  WaterParameter a, b;
  a.name = "turbidity";
  b.name = "ammonium";
  return {a, b};
}

TEST(Parameters, TheIndexOfOneUnitParameterIsItsValueBitForBit) {
  for (double v : {0.0, 0.123456789, 0.7, 1.0, -0.25}) {
    EXPECT_EQ(contamination_index({}, &v), v);
    WaterParameter p;
    p.name = "x";
    EXPECT_EQ(contamination_index({p}, &v), v);
    EXPECT_EQ(index_stddev({p}, &v), v);
    EXPECT_EQ(contamination_index({p}, &v, IndexRule::kWeightedMean), v);
  }
}

TEST(Parameters, TheIndexWeighsEachParameterNormalisedByItsRangeWithTheWorseEndAtOne) {
  WaterParameter ph, oxygen;
  ph.name = "ph";
  ph.lo = 6.0;
  ph.hi = 9.0;
  ph.weight = 3.0;
  oxygen.name = "oxygen";
  oxygen.lo = 0.0;
  oxygen.hi = 10.0;
  oxygen.low_is_worse = true;
  const std::vector<WaterParameter> p{ph, oxygen};
  const double v[] = {7.5, 2.0};  // ph halfway (0.5), oxygen low: (10 - 2) / 10 = 0.8
  const double s[] = {0.3, 1.0};  // normalised 0.1 and 0.1, weighted 0.3 and 0.1
  EXPECT_NEAR(index_stddev(p, s, IndexRule::kWeightedMean), std::sqrt(0.09 + 0.01) / 4.0, 1e-15);
  EXPECT_NEAR(contamination_index(p, v, IndexRule::kWeightedMean), (3.0 * 0.5 + 1.0 * 0.8) / 4.0, 1e-15);
  // The worst (weighted Tchebycheff): max(3 x 0.5, 1 x 0.8), and the std of the largest weighted term.
  EXPECT_NEAR(contamination_index(p, v, IndexRule::kWorst), 1.5, 1e-15);
  EXPECT_NEAR(index_stddev(p, s, IndexRule::kWorst), 0.3, 1e-15);
}

TEST(Parameters, InvalidListsAreRefusedNamingEachProblem) {
  WaterParameter a, b;
  a.name = "ph";
  b.name = "ph";
  b.weight = 0.0;
  b.lo = 2.0;
  b.hi = 1.0;
  const auto problems = validate_parameters({a, b, WaterParameter{}});
  const std::string all = [&] {
    std::string s;
    for (const auto& q : problems) s += q + "\n";
    return s;
  }();
  EXPECT_NE(all.find("parameters[1]: name 'ph' is used twice"), std::string::npos) << all;
  EXPECT_NE(all.find("parameters[1]: weight must be > 0"), std::string::npos) << all;
  EXPECT_NE(all.find("parameters[1]: range [lo, hi] needs finite lo < hi"), std::string::npos) << all;
  EXPECT_NE(all.find("parameters[2]: a name is required"), std::string::npos) << all;
  GpConfig gp;
  gp.parameters = two_parameters();
  gp.drift_estimate = true;
  const auto drift = gp.validate();
  EXPECT_TRUE(std::any_of(drift.begin(), drift.end(), [](const std::string& q) {
    return q.find("model.drift: estimate takes one water parameter") != std::string::npos;
  }));
}

Sample sample_at(int vehicle, double x, double y, double v0, double v1, std::int64_t tick) {
  Sample s;
  s.vehicle = vehicle;
  s.seq = static_cast<std::uint64_t>(tick);
  s.tick = tick;
  s.position = {x, y};
  s.value = v0;
  s.extra = {v1};
  return s;
}

// A learner of K parameters is K independent learners: each parameter's model equals a
// one-parameter learner given that parameter's values, bit for bit; its length-scale is the
// shortest, and its maxima are of the index.
TEST(Parameters, EachParameterIsLearnedAsIfAlone) {
  const LakeMap map = test::ellipse_map(30, 40);
  GpConfig multi;
  multi.parameters = two_parameters();
  multi.index_rule = IndexRule::kWeightedMean;
  GpConfig worst_rule = multi;
  worst_rule.index_rule = IndexRule::kWorst;
  Learner both(map, multi), worst(map, worst_rule), first(map, GpConfig{}), second(map, GpConfig{});
  for (int i = 0; i < 12; ++i) {
    const double x = 8.5 + i, y = 10.5 + (i * 7) % 20;
    const Sample s = sample_at(0, x, y, std::sin(0.3 * x), std::cos(0.2 * y) * 0.5 + 0.5, i);
    Sample only_second = s;
    only_second.value = s.extra[0];
    only_second.extra.clear();
    both.add_and_fit(s);
    worst.add_and_fit(s);
    Sample only_first = s;
    only_first.extra.clear();
    first.add_and_fit(only_first);
    second.add_and_fit(only_second);
  }
  ASSERT_EQ(both.num_parameters(), 2);
  std::vector<double> m, sd, m1, sd1;
  both.predict_lake(0, m, sd);
  first.predict_lake(m1, sd1);
  EXPECT_EQ(m, m1);
  EXPECT_EQ(sd, sd1);
  both.predict_lake(1, m, sd);
  second.predict_lake(m1, sd1);
  EXPECT_EQ(m, m1);
  EXPECT_EQ(sd, sd1);
  EXPECT_EQ(both.length_scale(), std::min(first.length_scale(), second.length_scale()));
  // The maxima are of the index: the mean of the two normalised means.
  std::vector<double> a, as, b, bs, im, is;
  both.predict_lake(0, a, as);
  both.predict_lake(1, b, bs);
  both.predict_lake(im, is);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_DOUBLE_EQ(im[i], 0.5 * (a[i] + b[i]));
  const Learner::Maxima mx = both.update_maxima();
  EXPECT_EQ(mx.max_mean, static_cast<int>(std::max_element(im.begin(), im.end()) - im.begin()));
  EXPECT_EQ(mx.max_uncertainty, static_cast<int>(std::max_element(is.begin(), is.end()) - is.begin()));
  // Under the worst rule, the larger of the two, and the larger std.
  std::vector<double> wm, ws;
  worst.predict_lake(wm, ws);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(wm[i], std::max(a[i], b[i]));
    EXPECT_EQ(ws[i], std::max(as[i], bs[i]));
  }
}

TEST(Parameters, ASampleWithoutOneValuePerParameterIsRefused) {
  const LakeMap map = test::ellipse_map(30, 40);
  Sample s = sample_at(0, 15.5, 20.5, 0.3, 0.4, 1);
  EXPECT_EQ(classify_sample(map, 4, s, 2).first, "");
  EXPECT_EQ(classify_sample(map, 4, s, 1).first, reason::kWrongValues);
  EXPECT_EQ(classify_sample(map, 4, s, 3).second,
            "sample from vehicle 0 carries 2 values; the mission measures 3 parameters");
  s.extra[0] = std::nan("");
  EXPECT_EQ(classify_sample(map, 4, s, 2).first, reason::kNonFinite);
}

struct MultiLake {
  LakeMap map = test::ellipse_map(60, 90);
  GroundTruth first = shekel_truth(map, {{18.0, 25.0, 40.0}, {42.0, 66.0, 90.0}});
  GroundTruth second = shekel_truth(map, {{40.0, 20.0, 60.0}, {20.0, 70.0, 50.0}});
};
const MultiLake& multi_lake() {
  static const MultiLake l;
  return l;
}

MissionConfig multi_mission(Planner planner = Planner::kAquafelFederated) {
  MissionConfig c = make_mission(planner, Profile::kImproved, 4, 60.0);
  c.total_distance = 200;  // on this small lake, 60 cells map no better than a zero map
  c.exploration_distance = 100;
  c.starts = {{20.5, 30.5}, {40.5, 30.5}, {20.5, 60.5}, {40.5, 60.5}};
  c.seed = 7;
  c.gp.parameters = two_parameters();
  // The weighted mean: on this small lake the worst rule (the default, better on the paper's
  // lake, docs/benchmarks.md) leaves the first parameter's second peak unvisited.
  c.gp.index_rule = IndexRule::kWeightedMean;
  return c;
}

// One named parameter of range [0, 1] is the paper's mission: the same run bit for bit.
TEST(Parameters, OneNamedUnitParameterRunsThePapersMission) {
  const MultiLake& l = multi_lake();
  MissionConfig plain = multi_mission();
  plain.gp.parameters.clear();
  MissionConfig named = plain;
  named.gp.parameters = {two_parameters()[0]};
  const RunResult a = simulate(l.map, l.first, plain), b = simulate(l.map, l.first, named);
  EXPECT_EQ(a.mean, b.mean);
  EXPECT_EQ(a.stddev, b.stddev);
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_TRUE(b.extra_mean.empty());
}

// Two parameters, federated and centralized: each parameter's map is learned from the same
// samples and scored against its own truth; the zone models carry both grids.
TEST(Parameters, AMissionMapsEveryParameter) {
  const MultiLake& l = multi_lake();
  for (Planner p : {Planner::kAquafelFederated, Planner::kAquafelCentralized}) {
    const MissionConfig c = multi_mission(p);
    const RunResult r = simulate(l.map, {&l.first, &l.second}, c);
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    ASSERT_EQ(r.extra_mean.size(), 1u);
    ASSERT_EQ(r.extra_mean[0].size(), r.mean.size());
    for (const Sample& s : r.taken) {
      ASSERT_EQ(s.extra.size(), 1u);
      EXPECT_EQ(s.value, l.first.sample_at(s.position, s.clock));
      EXPECT_EQ(s.extra[0], l.second.sample_at(s.position, s.clock));
    }
    const RunMetrics m0 = score_parameter(l.map, l.first, c, r, 0), m1 = score_parameter(l.map, l.second, c, r, 1);
    // Each map explains most of its field (against a zero map: 0.039 and 0.060).
    const std::vector<double> zero(r.mean.size(), 0.0);
    EXPECT_LT(m0.mse_lake, 0.5 * mean_squared_error(l.first.on_water(l.map), zero)) << to_string(p);
    EXPECT_LT(m1.mse_lake, 0.5 * mean_squared_error(l.second.on_water(l.map), zero)) << to_string(p);
    // Each map is its own parameter's: scored against the other truth it is far worse.
    const RunMetrics crossed = score_parameter(l.map, l.second, c, r, 0);
    EXPECT_GT(crossed.mse_lake, 3.0 * m1.mse_lake) << to_string(p);
    EXPECT_THROW(parameter_mean(r, 2), std::out_of_range);
  }
}

TEST(Parameters, AZoneNodeSendsOneGridPerParameterThroughEveryEncoding) {
  const MultiLake& l = multi_lake();
  for (const char* coding : {"f64", "f32", "f16", "q8", "q8-delta", "q8-delta+deflate"}) {
    MissionConfig c = multi_mission();
    ASSERT_TRUE(parse_model_coding(coding, &c.model_coding));
    c.fusion = FusionMode::kReplace;
    MissionServer server(l.map, c);
    ZoneNode node(l.map, c, 0);
    std::vector<Sample> exploration;
    for (int i = 0; i < 30; ++i) {
      const double x = 15.5 + i, y = 20.5 + (i * 11) % 50;
      exploration.push_back(sample_at(i % 4, x, y, l.first.sample({x, y}), l.second.sample({x, y}), 10 * i));
      ASSERT_TRUE(server.on_sample(exploration.back())) << server.last_rejection();
      ASSERT_TRUE(node.on_exploration_sample(exploration.back())) << node.last_rejection();
    }
    std::vector<double> field = l.first.on_water(l.map);
    ZonePlan plan;
    plan.zones = compute_action_zones(l.map, field, 4, 10.0, 0.33);
    plan.assignment = {0, 0, 0, 0};
    node.on_plan(plan);
    const ZoneModel z = node.model(false);
    ASSERT_EQ(z.extra.size(), 1u) << coding;
    EXPECT_EQ(z.extra[0].mean.size(), z.cells.size());
    if (!z.relative) {  // q8-delta: both 0 (no own samples)
      EXPECT_NE(z.extra[0].mean, z.mean) << coding;
    }
    server.on_zone_model(z);
    std::vector<std::vector<double>> mean, sd;
    server.final_maps(mean, sd);
    ASSERT_EQ(mean.size(), 2u);
    // Both maps on the zone's cells are the node's (replace fusion), within the encoding's step.
    const ZoneModel absolute1 = parameter_model(z, 1);
    std::vector<std::vector<double>> ref_mean, ref_sd;
    exploration_model(l.map, c.gp, exploration, ref_mean, ref_sd);
    for (std::size_t j = 0; j < z.cells.size(); ++j) {
      const double expected = z.relative ? ref_mean[1][z.cells[j]] + absolute1.mean[j] : absolute1.mean[j];
      EXPECT_NEAR(mean[1][z.cells[j]], expected, 1e-12) << coding;
    }
  }
}

/// A two-parameter mission on the in-memory bus with `faults`; `*live` points at the bus while it
/// runs (for crash conditions).
struct BusOutcome {
  RunResult result;
  long taken = 0;
  InMemoryBus::Stats stats;
};
BusOutcome bus_run(const FaultPlan& faults, std::uint64_t seed, InMemoryBus** live = nullptr) {
  const MultiLake& l = multi_lake();
  const MissionConfig c = multi_mission();
  WaterKeeper keeper(l.map, c.projection);
  TruthsSensor sensor({&l.first, &l.second});
  InMemoryBus bus(seed, faults);
  if (live) *live = &bus;
  BusOutcome o;
  MissionRoleHooks hooks;
  hooks.vehicle = [&o](VehicleRole& v) { v.on_sample_taken = [&o](const Sample&, double, bool) { ++o.taken; }; };
  add_mission_roles(bus, l.map, c, keeper, sensor, ProtocolConfig{}, hooks);
  o.stats = bus.run(3600.0);
  if (live) *live = nullptr;
  EXPECT_FALSE(o.stats.timed_out);
  auto* s = dynamic_cast<ServerRole*>(bus.role({RoleKind::kServer, 0}));
  EXPECT_TRUE(s && s->finished() && s->failure().empty()) << (s ? s->failure() : "no server");
  if (s) o.result = s->result();
  return o;
}

FaultPlan clean_plan() {
  FaultPlan f;
  f.delay_s = 0.001;
  return f;
}

/// A crash of `who` when the server has reached `phase` (restarting after `restart_s` if >= 0).
FaultPlan::Crash crash_in(Address who, Phase phase, InMemoryBus*& live, double restart_s = -1.0) {
  FaultPlan::Crash c;
  c.who = who;
  c.restart_after_s = restart_s;
  c.when = [&live, phase] {
    auto* s = live ? dynamic_cast<ServerRole*>(live->role({RoleKind::kServer, 0})) : nullptr;
    return s && s->mission().phase() == phase;
  };
  return c;
}

TEST(Parameters, UnderTwentyPercentLossTheMissionMapsEveryParameterAsWithoutLoss) {
  const BusOutcome reference = bus_run(clean_plan(), 11);
  ASSERT_EQ(reference.result.extra_mean.size(), 1u);
  for (std::uint64_t seed : {1, 2}) {
    FaultPlan lossy = clean_plan();
    lossy.jitter_s = 0.002;
    lossy.drop = 0.2;
    const BusOutcome o = bus_run(lossy, seed);
    EXPECT_GT(o.stats.dropped, 0);
    EXPECT_EQ(o.result.mean, reference.result.mean) << "seed " << seed;
    EXPECT_EQ(o.result.extra_mean, reference.result.extra_mean) << "seed " << seed;
    EXPECT_EQ(o.taken, reference.taken);
    EXPECT_EQ(o.result.fits + o.result.rejected_samples, o.taken);  // none lost
  }
}

// The journal keeps every parameter's values: a restarted server rebuilds the same mission.
TEST(Parameters, ARestartedServerRebuildsEveryParameterFromItsJournal) {
  const BusOutcome reference = bus_run(clean_plan(), 5);
  InMemoryBus* live = nullptr;
  FaultPlan f = clean_plan();
  f.crashes.push_back(crash_in({RoleKind::kServer, 0}, Phase::kExploitation, live, 3.0));
  const BusOutcome o = bus_run(f, 5, &live);
  EXPECT_EQ(o.stats.restarts, 1);
  EXPECT_EQ(o.result.mean, reference.result.mean);
  EXPECT_EQ(o.result.extra_mean, reference.result.extra_mean);
}

TEST(Parameters, AZoneTakenOverByTheServerIsMappedInEveryParameter) {
  const MultiLake& l = multi_lake();
  const BusOutcome reference = bus_run(clean_plan(), 5);
  InMemoryBus* live = nullptr;
  FaultPlan f = clean_plan();
  f.crashes.push_back(crash_in({RoleKind::kNode, 0}, Phase::kExploitation, live));
  const BusOutcome o = bus_run(f, 5, &live);
  EXPECT_EQ(o.stats.crashes, 1);
  const RunResult& r = o.result;
  EXPECT_TRUE(std::any_of(r.events.begin(), r.events.end(),
                          [](const PeerEvent& e) { return e.what == "zone taken over by the server"; }));
  ASSERT_EQ(r.extra_mean.size(), 1u);
  // The server's own model of the zone, from the resent samples, maps it about as well.
  const double clean0 = mean_squared_error(l.first.on_water(l.map), reference.result.mean);
  const double clean1 = mean_squared_error(l.second.on_water(l.map), reference.result.extra_mean[0]);
  EXPECT_LT(mean_squared_error(l.first.on_water(l.map), r.mean), 1.5 * clean0 + 1e-4);
  EXPECT_LT(mean_squared_error(l.second.on_water(l.map), r.extra_mean[0]), 1.5 * clean1 + 1e-4);
}

}  // namespace
}  // namespace aquafel
