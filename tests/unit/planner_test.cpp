#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "aquafel/core/mission.hpp"
#include "aquafel/core/random.hpp"
#include "aquafel/core/simulator.hpp"
#include "aquafel/core/swarm_guide.hpp"
#include "aquafel/core/truth.hpp"
#include "test_maps.hpp"

namespace aquafel {
namespace {

constexpr int kVehicles = 4;
constexpr double kTotal = 60.0;
constexpr double kExploration = 30.0;

/// ~60 x 90 elliptic lake with a two-peak Shekel field.
struct Lake {
  LakeMap map = test::ellipse_map(60, 90);
  GroundTruth truth = shekel_truth(map, {{18.0, 25.0, 40.0}, {42.0, 66.0, 90.0}});
};
const Lake& lake() {
  static const Lake l;
  return l;
}

MissionConfig mission(Planner planner, Profile profile) {
  MissionConfig c = make_mission(planner, profile, kVehicles, 60.0);
  c.total_distance = kTotal;
  if (c.two_phase()) c.exploration_distance = kExploration;
  c.starts = {{20.5, 30.5}, {40.5, 30.5}, {20.5, 60.5}, {40.5, 60.5}};
  c.seed = 7;
  return c;
}

struct Case {
  Planner planner;
  Profile profile;
};
std::string case_name(const ::testing::TestParamInfo<Case>& i) {
  return std::string(to_string(i.param.planner)) + "_" + to_string(i.param.profile);
}
std::vector<Case> all_cases() {
  std::vector<Case> out;
  for (Profile pr : {Profile::kReference, Profile::kImproved})
    for (Planner p : all_planners()) out.push_back({p, pr});
  return out;
}

class PlannerRun : public ::testing::TestWithParam<Case> {
 protected:
  static RunResult run(const MissionConfig& c) { return simulate(lake().map, lake().truth, c); }
};

TEST_P(PlannerRun, StaysInWaterStopsAtBudgetAndMapsEveryWaterCell) {
  const MissionConfig c = mission(GetParam().planner, GetParam().profile);
  const LakeMap& map = lake().map;
  const RunResult r = run(c);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  ASSERT_EQ(static_cast<int>(r.tracks.size()), kVehicles);
  ASSERT_EQ(static_cast<int>(r.distances.size()), kVehicles);
  EXPECT_GT(r.samples, kVehicles);
  EXPECT_GT(r.iterations, 0);
  EXPECT_EQ(r.rejected_samples, 0);

  // Every track point is in water; the odometry is the track length.
  for (int v = 0; v < kVehicles; ++v) {
    const auto& t = r.tracks[v];
    ASSERT_GE(t.size(), 2u);
    double len = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      ASSERT_TRUE(map.is_water(cell_of(t[i])))
          << "vehicle " << v << " point " << i << " at " << t[i].x << "," << t[i].y;
      if (i) len += distance(t[i - 1], t[i]);
    }
    EXPECT_NEAR(r.distances[v], len, 1e-9 * std::max(1.0, len)) << "vehicle " << v;
  }

  // Distance budget.
  const double leader = *std::max_element(r.distances.begin(), r.distances.end());
  if (c.clip_to_budget) {
    for (int v = 0; v < kVehicles; ++v)
      EXPECT_LE(r.distances[v], c.total_distance + 1e-9) << "vehicle " << v;
    EXPECT_NEAR(leader, c.total_distance, 1e-9);
  } else {
    const double slack = c.check_interval + 2.0 * c.vmax * std::sqrt(2.0);
    for (int v = 0; v < kVehicles; ++v)
      EXPECT_LE(r.distances[v], c.total_distance + slack) << "vehicle " << v;
    EXPECT_GE(leader, c.total_distance);
  }

  // One finite estimate per water cell.
  ASSERT_EQ(static_cast<int>(r.mean.size()), map.num_water());
  ASSERT_EQ(static_cast<int>(r.stddev.size()), map.num_water());
  for (int i = 0; i < map.num_water(); ++i) {
    ASSERT_TRUE(std::isfinite(r.mean[i])) << "cell " << i;
    ASSERT_TRUE(std::isfinite(r.stddev[i]) && r.stddev[i] >= 0.0) << "cell " << i;
  }

  // Two-phase planners make a zone plan for every vehicle; the others none.
  if (c.two_phase()) {
    EXPECT_GE(r.plan.zones.size(), 1);
    ASSERT_EQ(static_cast<int>(r.plan.assignment.size()), kVehicles);
    for (int z : r.plan.assignment) {
      EXPECT_GE(z, 0);
      EXPECT_LT(z, r.plan.zones.size());
    }
    ASSERT_EQ(static_cast<int>(r.switch_distances.size()), kVehicles);
    EXPECT_GE(*std::max_element(r.switch_distances.begin(), r.switch_distances.end()),
              c.exploration_distance);
    EXPECT_EQ(static_cast<int>(r.exploration_mean.size()), map.num_water());
    EXPECT_GT(r.switch_samples, 0);
  } else {
    EXPECT_EQ(r.plan.zones.size(), 0);
    EXPECT_TRUE(r.plan.assignment.empty());
  }
}

TEST_P(PlannerRun, FinalMapStaysWithinThePriorScale) {
  const MissionConfig c = mission(GetParam().planner, GetParam().profile);
  const RunResult r = run(c);
  ASSERT_EQ(static_cast<int>(r.mean.size()), lake().map.num_water());
  // Truth values lie in [0, 1]; a GP posterior std never exceeds the prior std sqrt(s2), and a
  // GP mean fitted to values in [0, 1] overshoots by a bounded amount.
  const double prior_sd = std::sqrt(c.gp.signal_variance);
  for (int i = 0; i < lake().map.num_water(); ++i) {
    ASSERT_LE(r.stddev[i], prior_sd * (1.0 + 1e-9)) << "cell " << i;
    ASSERT_LE(std::abs(r.mean[i]), 10.0) << "cell " << i;
  }
}

TEST_P(PlannerRun, SameConfigGivesIdenticalResults) {
  const MissionConfig c = mission(GetParam().planner, GetParam().profile);
  const RunResult a = run(c), b = run(c);
  ASSERT_EQ(a.tracks.size(), b.tracks.size());
  for (std::size_t v = 0; v < a.tracks.size(); ++v) {
    ASSERT_EQ(a.tracks[v].size(), b.tracks[v].size()) << "vehicle " << v;
    for (std::size_t i = 0; i < a.tracks[v].size(); ++i) {
      ASSERT_EQ(a.tracks[v][i].x, b.tracks[v][i].x);
      ASSERT_EQ(a.tracks[v][i].y, b.tracks[v][i].y);
    }
  }
  EXPECT_EQ(a.mean, b.mean);
  EXPECT_EQ(a.stddev, b.stddev);
  EXPECT_EQ(a.distances, b.distances);
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.plan.assignment, b.plan.assignment);
}

INSTANTIATE_TEST_SUITE_P(AllPlanners, PlannerRun, ::testing::ValuesIn(all_cases()), case_name);

// The reference profile's vehicles start with the authors' draws: Python's random.seed(seed),
// then uniform(0, 3) for x and y, vehicle by vehicle (REFERENCE §3).
TEST(Planner, ReferenceVehiclesStartWithTheAuthorsDraws) {
  const MissionConfig c = mission(Planner::kAquafelFederated, Profile::kReference);
  ASSERT_TRUE(c.fleet_stream);
  WaterKeeper keeper(lake().map, c.projection);
  TruthSensor sensor(lake().truth);
  PyRandom python(c.seed);
  for (int k = 0; k < c.vehicles; ++k) {
    const VehicleAgent a(k, c.starts[k], keeper, vehicle_config(c, k), vehicle_seed(c, k), sensor);
    const double vx = python.uniform(0, 3), vy = python.uniform(0, 3);
    EXPECT_EQ(a.state().velocity.x, vx) << "vehicle " << k;
    EXPECT_EQ(a.state().velocity.y, vy) << "vehicle " << k;
  }
  const MissionConfig own = mission(Planner::kAquafelFederated, Profile::kImproved);
  EXPECT_FALSE(own.fleet_stream);
  EXPECT_NE(vehicle_seed(own, 0), vehicle_seed(own, 1));
}

TEST(Planner, DifferentSeedsGiveDifferentSwarmRuns) {
  MissionConfig c = mission(Planner::kClassicPso, Profile::kReference);
  const RunResult a = simulate(lake().map, lake().truth, c);
  c.seed = 8;
  const RunResult b = simulate(lake().map, lake().truth, c);
  EXPECT_NE(a.tracks, b.tracks);
}

TEST(Planner, ScoreReportsOneZoneMetricPerGroundTruthZone) {
  const MissionConfig c = mission(Planner::kAquafelFederated, Profile::kReference);
  const RunResult r = simulate(lake().map, lake().truth, c);
  const RunMetrics m = score(lake().map, lake().truth, c, r);
  EXPECT_NEAR(m.mse_lake, mean_squared_error(lake().truth.on_water(lake().map), r.mean), 1e-15);
  EXPECT_EQ(m.peak_error.size(), 2u);  // two well-separated peaks
  EXPECT_EQ(m.mse_zones.size(), 2u);
}

// With fewer zones than vehicles (two peaks, four vehicles) and spare_vehicles_explore, each zone
// gets one vehicle and the two spare ones go on exploring under the server's guidance, federated
// and centralized: every vehicle travels (about) its budget, and the map is less uncertain outside the
// zones than when the spares double up in them.
TEST(Planner, SpareVehiclesGoOnExploringTheLake) {
  for (Planner planner : {Planner::kAquafelFederated, Planner::kAquafelCentralized}) {
    MissionConfig c = mission(planner, Profile::kImproved);
    c.zones.threshold_fraction = 0.6;  // zone centres near the two peaks only
    c.spare_vehicles_explore = false;  // the paper's assignment (improved's default is true)
    const RunResult doubled = simulate(lake().map, lake().truth, c);
    c.spare_vehicles_explore = true;
    const RunResult spare = simulate(lake().map, lake().truth, c);
    const auto& plan = spare.plan;
    const int zones = plan.zones.size();
    ASSERT_GE(zones, 1) << to_string(planner);
    ASSERT_LT(zones, kVehicles) << to_string(planner);
    ASSERT_EQ(doubled.plan.zones.size(), zones);
    EXPECT_EQ(std::count(plan.assignment.begin(), plan.assignment.end(), -1), kVehicles - zones) << to_string(planner);
    for (int k = 0; k < zones; ++k) EXPECT_EQ(std::count(plan.assignment.begin(), plan.assignment.end(), k), 1);
    EXPECT_EQ(std::count(doubled.plan.assignment.begin(), doubled.plan.assignment.end(), -1), 0);
    // The leader ends the mission: the others travel nearly their budget.
    for (double d : spare.distances) EXPECT_GT(d, 0.9 * kTotal) << to_string(planner);
    auto outside_sd = [&](const RunResult& r) {
      double sum = 0.0;
      int n = 0;
      for (int i = 0; i < lake().map.num_water(); ++i)
        if (r.plan.zones.zone_of[i] < 0) sum += r.stddev[i], ++n;
      return n > 0 ? sum / n : 0.0;
    };
    EXPECT_LT(outside_sd(spare), outside_sd(doubled)) << to_string(planner);
  }
}

TEST(Planner, InvalidMissionIsRejected) {
  MissionConfig c = mission(Planner::kAquafelFederated, Profile::kReference);
  c.exploration_distance = c.total_distance + 1.0;
  EXPECT_FALSE(c.validate().empty());
  EXPECT_THROW(simulate(lake().map, lake().truth, c), std::invalid_argument);
}

}  // namespace
}  // namespace aquafel

namespace aquafel {
namespace {
// A run's status is the server role's failure (simulator.cpp); an invalid mission never runs.
TEST(Simulate, AnInvalidMissionIsRefusedNamingTheProblem) {
  MissionConfig c = mission(Planner::kClassicPso, Profile::kReference);
  c.vehicles = 0;
  c.starts.clear();
  try {
    simulate(lake().map, lake().truth, c);
    ADD_FAILURE() << "an invalid mission ran";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("vehicles must be >= 1"), std::string::npos) << e.what();
  }
}

TEST(Simulate, MaxIterationsEndsAMissionThatCannotUseItsBudget) {
  MissionConfig c = mission(Planner::kClassicPso, Profile::kReference);
  c.total_distance = 1e5;  // far beyond what the fleet travels in 30 iterations
  c.check_interval = 0.0;
  c.stuck_leader_stop = false;
  c.max_iterations = 30;
  const RunResult r = simulate(lake().map, lake().truth, c);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_LE(r.iterations, 32);
  EXPECT_GE(r.iterations, 30);
}
}  // namespace
}  // namespace aquafel

namespace aquafel {
namespace {

TEST(ZoneCoefficients, SeekThePeakUntilASampleLiesAtItThenMapTheZone) {
  MissionConfig m = make_mission(Planner::kAquafelFederated, Profile::kImproved, 4, 60.0);
  ASSERT_TRUE(m.zone_map_after_peak);
  ASSERT_EQ(m.seek_memory_weight, 0.25);
  const Vec2 peak{20.5, 30.5};
  const Coefficients before = zone_coefficients(m, {{10.5, 30.5}}, peak);
  EXPECT_EQ(before.c1, 0.25 * m.exploit.c1);  // the memory terms weakened: go for the peak
  EXPECT_EQ(before.c2, 0.25 * m.exploit.c2);
  EXPECT_EQ(before.c3, m.exploit.c3);
  EXPECT_EQ(before.c4, m.exploit.c4);
  const Coefficients after = zone_coefficients(m, {{10.5, 30.5}, {21.0, 31.0}}, peak);
  EXPECT_EQ(after.c1, m.explore.c1);
  EXPECT_EQ(after.c2, m.explore.c2);
  EXPECT_EQ(after.c3, m.explore.c3);
  EXPECT_EQ(after.c4, m.exploit.c4);
  const MissionConfig ref = make_mission(Planner::kAquafelFederated, Profile::kReference, 4, 60.0);
  EXPECT_EQ(zone_coefficients(ref, {peak}, peak).c3, ref.exploit.c3);  // the authors' exploitation
  EXPECT_EQ(zone_coefficients(ref, {{10.5, 30.5}}, peak).c1, ref.exploit.c1);
  EXPECT_EQ(zone_coefficients(ref, {{10.5, 30.5}}, peak).c2, ref.exploit.c2);
}

}  // namespace
}  // namespace aquafel

namespace aquafel {
namespace {

// Spare vehicles' targets after the switch (improved): the near worthwhile cell rather than the
// highest std across the lake, kept until reached, released when learned, given up when the
// spare comes no closer.
struct SpareField {
  LakeMap map = test::rectangle_map(60, 30);
  std::vector<int> cells;
  std::vector<double> sd;
  MissionConfig m = make_mission(Planner::kAquafelFederated, Profile::kImproved, 2, 60.0);
  SpareField() {
    for (int i = 0; i < map.num_water(); ++i) cells.push_back(i);
    sd.assign(static_cast<std::size_t>(map.num_water()), 0.1);
  }
  void set(int x, int y, double v) { sd[static_cast<std::size_t>(map.water_index({x, y}))] = v; }
};

TEST(SpareTargets, ASpareTakesTheNearWorthwhileCellAndKeepsItUntilThere) {
  SpareField f;
  ASSERT_EQ(f.m.spare_target_travel_cost, 0.5);
  ASSERT_EQ(f.m.spare_target_commit, 0.5);
  f.set(25, 15, 0.95);  // 20 cells from the spare
  f.set(58, 15, 1.0);   // across the lake
  SpareTargets t;
  // Vehicle 0 has a zone; vehicle 1 is the spare.
  std::vector<Vec2> at{{30.0, 5.0}, {5.0, 15.0}};
  EXPECT_EQ(t.update(f.map, f.cells, f.sd, at, {1}, f.m)[1], (Vec2{25.0, 15.0}));
  MissionConfig highest = f.m;
  highest.spare_target_travel_cost = 0.0;
  SpareTargets h;
  EXPECT_EQ(h.update(f.map, f.cells, f.sd, at, {1}, highest)[1], (Vec2{58.0, 15.0}));

  // The std rises elsewhere, next to the spare: it keeps its target while it gets closer.
  f.set(25, 15, 0.9);
  f.set(8, 18, 0.99);
  at[1] = {12.0, 15.0};
  EXPECT_EQ(t.update(f.map, f.cells, f.sd, at, {1}, f.m)[1], (Vec2{25.0, 15.0}));
  // Within half the separation (10 cells) of it: reached (and learned), a new one.
  f.set(25, 15, 0.2);
  at[1] = {18.0, 15.0};
  const Vec2 next = t.update(f.map, f.cells, f.sd, at, {1}, f.m)[1];
  EXPECT_FALSE(next == (Vec2{25.0, 15.0}));
  EXPECT_EQ(t.kept(1), f.map.water_index({static_cast<int>(next.x), static_cast<int>(next.y)}));
  // Vehicles with a zone keep nothing.
  EXPECT_EQ(t.kept(0), -1);
}

TEST(SpareTargets, ALearnedTargetIsReleasedAndOneTheSpareCannotReachIsGivenUp) {
  SpareField f;
  f.set(40, 15, 1.0);
  SpareTargets t;
  std::vector<Vec2> at{{5.0, 5.0}};
  ASSERT_EQ(t.update(f.map, f.cells, f.sd, at, {0}, f.m)[0], (Vec2{40.0, 15.0}));
  // Another vehicle's samples learned it: below half the highest, released.
  f.set(40, 15, 0.3);
  f.set(5, 25, 0.8);
  EXPECT_EQ(t.update(f.map, f.cells, f.sd, at, {0}, f.m)[0], (Vec2{5.0, 25.0}));
  EXPECT_TRUE(t.given_up(0).empty());
  // The spare stays where it is (pinned against a shore): after kNoProgressUpdates updates it
  // gives the target up, and no later target lies within the separation of it.
  at[0] = {20.0, 5.0};
  for (int k = 0; k < SpareTargets::kNoProgressUpdates - 1; ++k)
    EXPECT_EQ(t.update(f.map, f.cells, f.sd, at, {0}, f.m)[0], (Vec2{5.0, 25.0})) << k;
  const Vec2 after = t.update(f.map, f.cells, f.sd, at, {0}, f.m)[0];
  ASSERT_EQ(t.given_up(0).size(), 1u);
  EXPECT_EQ(t.given_up(0)[0], (Vec2{5.0, 25.0}));
  EXPECT_GE(distance(after, Vec2{5.0, 25.0}), f.m.target_separation);
}

}  // namespace
}  // namespace aquafel
